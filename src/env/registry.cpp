#include "env/registry.h"

#include "util/error.h"

namespace env {

const char* const kMT10Names[kMT10Count] = {
    "reach",       "push",         "pick-place",           "door-open",       "drawer-open",
    "drawer-close", "button-press-topdown", "peg-insert-side", "window-open", "window-close"};

using Factory = std::unique_ptr<Task> (*)();

// the tasks whose code exists, by MT10 index; add a line when a task lands
static Factory factory_of(int index) {
  switch (index) {
    case 0: return make_reach_task;
    case 1: return make_push_task;
    case 2: return make_pick_place_task;
    case 3: return make_door_open_task;
    case 4: return make_drawer_open_task;
    case 5: return make_drawer_close_task;
    case 6: return make_button_press_topdown_task;
    case 7: return make_peg_insert_side_task;
    case 8: return make_window_open_task;
    case 9: return make_window_close_task;
    default: return nullptr;
  }
}

int mt10_index(const std::string& name) {
  std::string n = name;
  if (n.size() > 3 && n.compare(n.size() - 3, 3, "-v2") == 0) n.resize(n.size() - 3);
  for (int i = 0; i < kMT10Count; ++i)
    if (n == kMT10Names[i]) return i;
  return -1;
}

bool task_available(int index) {
  return index >= 0 && index < kMT10Count && factory_of(index) != nullptr;
}

std::vector<int> available_tasks() {
  std::vector<int> out;
  for (int i = 0; i < kMT10Count; ++i)
    if (task_available(i)) out.push_back(i);
  return out;
}

std::unique_ptr<Task> make_task(int index) {
  if (index < 0 || index >= kMT10Count) util::fail("task index %d is not an MT10 task", index);
  Factory f = factory_of(index);
  if (!f) util::fail("task '%s' is not implemented in this build", kMT10Names[index]);
  return f();
}

std::unique_ptr<Task> make_task(const std::string& name) {
  int i = mt10_index(name);
  if (i < 0) util::fail("unknown task '%s' (expected an MT10 name such as reach, push)", name.c_str());
  return make_task(i);
}

}  // namespace env
