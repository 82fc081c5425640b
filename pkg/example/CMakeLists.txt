# A user's project against an installed GADPP: find_package(gadpp) and the
# imported target gadpp::gadpp. make test-install configures it with
# CMAKE_PREFIX_PATH pointing into its temporary DESTDIR.
cmake_minimum_required(VERSION 3.13)
project(gadpp_plan_demo C)
find_package(gadpp 0.1 REQUIRED)
message(STATUS "gadpp ${gadpp_VERSION}, real ${GADPP_REAL}, GADPP_PLAN_MAX_CTRL ${GADPP_PLAN_MAX_CTRL}")
add_executable(plan_demo plan_demo.c)
target_link_libraries(plan_demo PRIVATE gadpp::gadpp)
add_executable(plan_demo_static plan_demo.c)
target_link_libraries(plan_demo_static PRIVATE gadpp::gadpp_static)
