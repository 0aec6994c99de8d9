#include "stap_dds/component_main.hpp"

STAP_COMPONENT_MAIN("robot_contract::ScriptedRobotServer")
