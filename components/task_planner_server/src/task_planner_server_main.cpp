#include "stap_dds/component_main.hpp"

STAP_COMPONENT_MAIN("task_planner_server::TaskPlannerServer")
