// The task tables: all fifty Meta-World V2 tasks in MT50 order (with a factory for each task
// whose code exists) and the MT10 subset in MT10 order, with name -> index lookups.
// Adding a task: implement its factory in task_<name>.cpp and fill its row in registry.cpp.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "env/task.h"

namespace env {

// the ten MT10 tasks in MT10 order (Meta-World names without "-v2")
constexpr int kMT10Count = 10;
extern const char* const kMT10Names[kMT10Count];

// one factory per MT10 task (each defined in its task_<name>.cpp)
std::unique_ptr<Task> make_reach_task();
std::unique_ptr<Task> make_push_task();
std::unique_ptr<Task> make_pick_place_task();
std::unique_ptr<Task> make_door_open_task();
std::unique_ptr<Task> make_drawer_open_task();
std::unique_ptr<Task> make_drawer_close_task();
std::unique_ptr<Task> make_button_press_topdown_task();
std::unique_ptr<Task> make_peg_insert_side_task();
std::unique_ptr<Task> make_window_open_task();
std::unique_ptr<Task> make_window_close_task();

// every Meta-World V2 task in MT50 order (names without "-v2")
constexpr int kMT50Count = 50;
const char* mt50_name(int mt50_index);
// MT50 index of a task name (0..49, "-v2" optional), -1 if it is not a Meta-World V2 name
int mt50_index(const std::string& name);
// whether the task's code is linked in (its row has a factory)
bool mt50_task_available(int mt50_index);

// MT10 index of a task name (0..9), -1 if it is not an MT10 name
int mt10_index(const std::string& name);
// whether the task's code is linked in (its line is in the table)
bool task_available(int mt10_index);
// the available tasks' MT10 indices, in MT10 order
std::vector<int> available_tasks();
// a new task object by Meta-World name (any MT50 task) or MT10 index; an unknown or
// unimplemented task throws util::Error
std::unique_ptr<Task> make_task(const std::string& name);
std::unique_ptr<Task> make_task(int mt10_index);

}  // namespace env
