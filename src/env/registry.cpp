#include "env/registry.h"

#include "util/error.h"
#include "util/text.h"

namespace env {

const char* const kMT10Names[kMT10Count] = {
    "reach",       "push",         "pick-place",           "door-open",
    "drawer-open", "drawer-close", "button-press-topdown", "peg-insert-side",
    "window-open", "window-close"};

using Factory = std::unique_ptr<Task> (*)();

// the factories of the forty tasks beyond MT10, one block per part of the MT50 spec
// (part 1)
std::unique_ptr<Task> make_assembly_task();
std::unique_ptr<Task> make_basketball_task();
std::unique_ptr<Task> make_bin_picking_task();
std::unique_ptr<Task> make_box_close_task();
std::unique_ptr<Task> make_button_press_topdown_wall_task();
std::unique_ptr<Task> make_button_press_task();
std::unique_ptr<Task> make_button_press_wall_task();
std::unique_ptr<Task> make_coffee_button_task();
std::unique_ptr<Task> make_coffee_pull_task();
std::unique_ptr<Task> make_coffee_push_task();
// (part 2)
std::unique_ptr<Task> make_dial_turn_task();
std::unique_ptr<Task> make_disassemble_task();
std::unique_ptr<Task> make_door_close_task();
std::unique_ptr<Task> make_door_lock_task();
std::unique_ptr<Task> make_door_unlock_task();
std::unique_ptr<Task> make_faucet_open_task();
std::unique_ptr<Task> make_faucet_close_task();
std::unique_ptr<Task> make_hammer_task();
std::unique_ptr<Task> make_hand_insert_task();
std::unique_ptr<Task> make_handle_press_side_task();
// (part 3)
std::unique_ptr<Task> make_handle_press_task();
std::unique_ptr<Task> make_handle_pull_side_task();
std::unique_ptr<Task> make_handle_pull_task();
std::unique_ptr<Task> make_lever_pull_task();
std::unique_ptr<Task> make_pick_place_wall_task();
std::unique_ptr<Task> make_pick_out_of_hole_task();
std::unique_ptr<Task> make_push_back_task();
std::unique_ptr<Task> make_plate_slide_task();
std::unique_ptr<Task> make_plate_slide_side_task();
std::unique_ptr<Task> make_plate_slide_back_task();
// (part 4)
std::unique_ptr<Task> make_peg_unplug_side_task();
std::unique_ptr<Task> make_plate_slide_back_side_task();
std::unique_ptr<Task> make_push_wall_task();
std::unique_ptr<Task> make_soccer_task();
std::unique_ptr<Task> make_stick_pull_task();
std::unique_ptr<Task> make_stick_push_task();
std::unique_ptr<Task> make_reach_wall_task();
std::unique_ptr<Task> make_shelf_place_task();
std::unique_ptr<Task> make_sweep_task();
std::unique_ptr<Task> make_sweep_into_task();

// every Meta-World V2 task in MT50 order with its factory (nullptr: not implemented yet)
struct TaskRow {
  const char* name;
  Factory make;
};
static const TaskRow kMT50Table[kMT50Count] = {
    {"assembly", make_assembly_task},                                    // 0  part 1
    {"basketball", make_basketball_task},                                // 1  part 1
    {"bin-picking", make_bin_picking_task},                              // 2  part 1
    {"box-close", make_box_close_task},                                  // 3  part 1
    {"button-press-topdown", make_button_press_topdown_task},            // 4  MT10
    {"button-press-topdown-wall", make_button_press_topdown_wall_task},  // 5  part 1
    {"button-press", make_button_press_task},                            // 6  part 1
    {"button-press-wall", make_button_press_wall_task},                  // 7  part 1
    {"coffee-button", make_coffee_button_task},                          // 8  part 1
    {"coffee-pull", make_coffee_pull_task},                              // 9  part 1
    {"coffee-push", make_coffee_push_task},                              // 10 part 1

    {"dial-turn", make_dial_turn_task},                  // 11 part 2
    {"disassemble", make_disassemble_task},              // 12 part 2
    {"door-close", make_door_close_task},                // 13 part 2
    {"door-lock", make_door_lock_task},                  // 14 part 2
    {"door-open", make_door_open_task},                  // 15 MT10
    {"door-unlock", make_door_unlock_task},              // 16 part 2
    {"hand-insert", make_hand_insert_task},              // 17 part 2
    {"drawer-close", make_drawer_close_task},            // 18 MT10
    {"drawer-open", make_drawer_open_task},              // 19 MT10
    {"faucet-open", make_faucet_open_task},              // 20 part 2
    {"faucet-close", make_faucet_close_task},            // 21 part 2
    {"hammer", make_hammer_task},                        // 22 part 2
    {"handle-press-side", make_handle_press_side_task},  // 23 part 2

    {"handle-press", make_handle_press_task},          // 24 part 3
    {"handle-pull-side", make_handle_pull_side_task},  // 25 part 3
    {"handle-pull", make_handle_pull_task},            // 26 part 3
    {"lever-pull", make_lever_pull_task},              // 27 part 3
    {"peg-insert-side", make_peg_insert_side_task},    // 28 MT10
    {"pick-place-wall", make_pick_place_wall_task},    // 29 part 3
    {"pick-out-of-hole", make_pick_out_of_hole_task},  // 30 part 3
    {"reach", make_reach_task},                        // 31 MT10
    {"push-back", make_push_back_task},                // 32 part 3
    {"push", make_push_task},                          // 33 MT10
    {"pick-place", make_pick_place_task},              // 34 MT10
    {"plate-slide", make_plate_slide_task},            // 35 part 3
    {"plate-slide-side", make_plate_slide_side_task},  // 36 part 3
    {"plate-slide-back", make_plate_slide_back_task},  // 37 part 3

    {"plate-slide-back-side", make_plate_slide_back_side_task},  // 38 part 4
    {"peg-unplug-side", make_peg_unplug_side_task},              // 39 part 4
    {"soccer", make_soccer_task},                                // 40 part 4
    {"stick-push", make_stick_push_task},                        // 41 part 4
    {"stick-pull", make_stick_pull_task},                        // 42 part 4
    {"push-wall", make_push_wall_task},                          // 43 part 4
    {"reach-wall", make_reach_wall_task},                        // 44 part 4
    {"shelf-place", make_shelf_place_task},                      // 45 part 4
    {"sweep-into", make_sweep_into_task},                        // 46 part 4
    {"sweep", make_sweep_task},                                  // 47 part 4
    {"window-open", make_window_open_task},                      // 48 MT10
    {"window-close", make_window_close_task},                    // 49 MT10
};

// a name without Meta-World's "-v2" suffix
static std::string strip_v2(const std::string& name) {
  std::string n = name;
  if (n.size() > 3 && n.compare(n.size() - 3, 3, "-v2") == 0) n.resize(n.size() - 3);
  return n;
}

const char* mt50_name(int index) {
  PACO_CHECK(index >= 0 && index < kMT50Count, "MT50 index out of range");
  return kMT50Table[index].name;
}

int mt50_index(const std::string& name) {
  const std::string n = strip_v2(name);
  for (int i = 0; i < kMT50Count; ++i)
    if (n == kMT50Table[i].name) return i;
  return -1;
}

bool mt50_task_available(int index) {
  return index >= 0 && index < kMT50Count && kMT50Table[index].make != nullptr;
}

int mt10_index(const std::string& name) {
  const std::string n = strip_v2(name);
  for (int i = 0; i < kMT10Count; ++i)
    if (n == kMT10Names[i]) return i;
  return -1;
}

bool task_available(int index) {
  return index >= 0 && index < kMT10Count && mt50_task_available(mt50_index(kMT10Names[index]));
}

std::vector<int> available_tasks() {
  std::vector<int> out;
  for (int i = 0; i < kMT10Count; ++i)
    if (task_available(i)) out.push_back(i);
  return out;
}

std::unique_ptr<Task> make_task(int index) {
  if (index < 0 || index >= kMT10Count) util::fail("task index %d is not an MT10 task", index);
  return make_task(std::string(kMT10Names[index]));
}

std::unique_ptr<Task> make_task(const std::string& name) {
  const int i = mt50_index(name);
  if (i < 0) {
    std::vector<std::string> names(kMT50Count);
    for (int k = 0; k < kMT50Count; ++k) names[k] = kMT50Table[k].name;
    const std::string near = util::did_you_mean(strip_v2(name), names);
    util::fail(
        "unknown task '%s'%s", name.c_str(),
        near.empty() ? " (expected a Meta-World V2 name such as reach, push)" : near.c_str());
  }
  if (!kMT50Table[i].make)
    util::fail("task '%s' is not implemented in this build", kMT50Table[i].name);
  return kMT50Table[i].make();
}

}  // namespace env
