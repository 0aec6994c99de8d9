// stap_container: runs several components in one process (composition), like a ROS 2 component container.
#include "stap_dds/component_main.hpp"

int main(int argc, char** argv) { return stap::dds::component_main(argc, argv, "", STAP_THIS_BUILD); }
