include("${CMAKE_CURRENT_LIST_DIR}/stap_conventions.cmake")
