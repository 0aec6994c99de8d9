#include "stap_dds/component_main.hpp"

STAP_COMPONENT_MAIN("planner_server::PlannerServer")
