cmake_minimum_required(VERSION 3.16)
project(stap_system_tests NONE)

# System tests: launch component graphs through the user-facing scripts and check what they print.
# DDS domains 80-99 belong to these tests. The graph comes from the installed workspace (package.xml orders
# this package after the components it launches).

include(CTest)

if(BUILD_TESTING)
  set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
  add_test(NAME demo_script COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_demo.sh ${ROOT})
  set_tests_properties(demo_script PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=90")
  add_test(NAME stapctl_graph COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_stapctl.sh ${ROOT})
  set_tests_properties(stapctl_graph PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=91")
  add_test(NAME sim_server_from_stapctl COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_sim_server.sh ${ROOT})
  set_tests_properties(sim_server_from_stapctl PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=92")
  # --help, unknown options and --version of every command the README shows; its quick commands run for real.
  add_test(NAME cli_of_readme_commands COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_cli.sh ${ROOT})
  set_tests_properties(cli_of_readme_commands PROPERTIES TIMEOUT 300 ENVIRONMENT "STAP_DOMAIN_ID=93")
  # A Cyclone DDS client of executive/solve: one request, sent once, in a private network namespace.
  add_test(NAME cyclone_client_of_solve COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_cyclone_solve.sh ${ROOT})
  set_tests_properties(cyclone_client_of_solve PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=94")
  # The demo through a secured graph (DDS Security: keystore from launch_scripts/security.sh).
  add_test(NAME secure_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_secure_demo.sh ${ROOT})
  set_tests_properties(secure_demo PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=95")
  # Permissions derived from the components (stapctl topics --component): equal to the live graph's topics,
  # the call goes through, a missing topic is denied.
  add_test(NAME derived_permissions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_derived_permissions.sh ${ROOT})
  set_tests_properties(derived_permissions PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=99;STAP_TOPICS_DOMAIN=199")
  # Task and motion planning from stapctl: a TAMP problem, a goal, bad PDDL, an unsolvable goal.
  add_test(NAME goal_solve_from_stapctl COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_goal_solve.sh ${ROOT})
  set_tests_properties(goal_solve_from_stapctl PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=97")
  # perception_server from stapctl: an image directory with a good view and bad frames, a bad camera file.
  add_test(NAME perception_server_from_stapctl COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_perception_server.sh ${ROOT})
  set_tests_properties(perception_server_from_stapctl PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=96")
  # Planning from perception (launch_scripts/perception_demo.sh): the camera renders the simulator, perception
  # reads it back, the executive plans from that; every object within 10 mm, views and overlays written.
  add_test(NAME perception_demo COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_perception_demo.sh ${ROOT})
  set_tests_properties(perception_demo PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=149")
  # Long jobs killed with SIGKILL at random points and re-run end exactly as uninterrupted runs (no DDS).
  add_test(NAME resume_after_kill COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_resume_after_kill.sh ${ROOT})
  set_tests_properties(resume_after_kill PROPERTIES TIMEOUT 400)
  # SIGKILL of sim_server, then of skill_server, during a solve: UNAVAILABLE naming it within 10 s; restarted, served.
  add_test(NAME kill_during_solve COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_kill_during_solve.sh ${ROOT})
  set_tests_properties(kill_during_solve PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=89")
  # launch_scripts/supervise.sh: a killed sim_server comes back with back-off; stapctl list counts the restarts.
  add_test(NAME supervised_restart COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_supervisor.sh ${ROOT})
  set_tests_properties(supervised_restart PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=88")
  # Load (launch_scripts/bench_load.sh, small): 4 x 4 concurrent solves and 100 rollouts from 4 clients, exactly
  # one reply each (a result or UNAVAILABLE: queue full), nothing executed twice, no component lost.
  add_test(NAME load_one_reply_each COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_load.sh ${ROOT})
  set_tests_properties(load_one_reply_each PROPERTIES TIMEOUT 90 ENVIRONMENT "STAP_DOMAIN_ID=87")
  # 10 solves with 2 random kills of a supervised graph (launch_scripts/fault_run.sh): every request answered.
  add_test(NAME faults_every_request_answered COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_faults.sh ${ROOT})
  set_tests_properties(faults_every_request_answered PROPERTIES TIMEOUT 150 ENVIRONMENT "STAP_DOMAIN_ID=86")
  # The executive SIGKILLed mid-solve and restarted on the same journal_dir: the resent request is answered aborted.
  add_test(NAME executive_journal COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_executive_journal.sh ${ROOT})
  set_tests_properties(executive_journal PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=152")
  # An executive still starting answers UNAVAILABLE 'is starting', uncached: stapctl's resend once active is planned.
  add_test(NAME resend_while_starting COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_resend_while_starting.sh ${ROOT})
  set_tests_properties(resend_while_starting PROPERTIES TIMEOUT 120 ENVIRONMENT "STAP_DOMAIN_ID=159")
  # The graph across three network namespaces joined by veth pairs (config/dds/lan.xml, UDP only): the same plan.
  add_test(NAME graph_across_hosts COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/system/test_lan_hosts.sh ${ROOT}
    ${CMAKE_CURRENT_BINARY_DIR}/lan_hosts_out)
  set_tests_properties(graph_across_hosts PROPERTIES TIMEOUT 180 ENVIRONMENT "STAP_DOMAIN_ID=98")
endif()
install(FILES package.xml DESTINATION share/${PROJECT_NAME})
