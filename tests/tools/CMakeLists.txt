# The cyclik tool: its argument parser (a unit test), and the tool itself run once per
# subcommand, --help, and a bad argument that must exit with 2 and name the argument.
cyclik_add_test(cyclik_tool_args_test
  SOURCES args_test.cpp
  LIBRARIES cyclik_tool_args)

set(_cyclik_models ${PROJECT_SOURCE_DIR}/models)
add_test(NAME cyclik_tool_help COMMAND cyclik_tool --help)
add_test(NAME cyclik_tool_ik COMMAND cyclik_tool ik ${_cyclik_models}/f200i.urdf
  --goal 0.45 0.1 0.3 180 0 0)
add_test(NAME cyclik_tool_ik_nccd COMMAND cyclik_tool ik ${_cyclik_models}/f200i.urdf
  --goal 0.45 0.1 0.3 180 0 0 --method nccd)
add_test(NAME cyclik_tool_check COMMAND cyclik_tool check ${_cyclik_models}/kr16.urdf
  --q 0 -1.2 1.0 0 0.5 0 --samples 2000)
add_test(NAME cyclik_tool_plan COMMAND cyclik_tool plan ${_cyclik_models}/kr16.urdf
  --scene ${PROJECT_SOURCE_DIR}/demos/data/kr16_bin_scene.json
  --start -1.1 -1.0 0.6 0 1.5 0 --goal 1.25 -0.85 0.55 180 0 17
  --out ${CMAKE_CURRENT_BINARY_DIR}/path.csv)
# A mistake: exit status 2, the message naming the argument, the usage of the subcommand.
add_test(NAME cyclik_tool_bad_argument COMMAND sh -c
  "out=$(\"$0\" ik \"$1\" --goal 0.45 0.1 2>&1); rc=$?; printf '%s\\n' \"$out\"; [ $rc -eq 2 ] &&
   printf '%s' \"$out\" | grep -q -- 'takes 3 or 6 numbers' &&
   printf '%s' \"$out\" | grep -q 'usage: cyclik ik'"
  $<TARGET_FILE:cyclik_tool> ${_cyclik_models}/f200i.urdf)
set_tests_properties(cyclik_tool_help cyclik_tool_ik cyclik_tool_ik_nccd cyclik_tool_check
  cyclik_tool_plan cyclik_tool_bad_argument PROPERTIES TIMEOUT 120)
# The stock MBM Fetch files, unchanged: the arm group (torso_lift_link -> wrist_roll_link) in a
# state that reaches through the mobile base is IN COLLISION with base_link, a link above the
# group's base; the SRDF's pairs of links the URDF lacks are skipped with a warning. A --hold of a
# joint that is planned is refused naming it.
set(_cyclik_fetch ${PROJECT_SOURCE_DIR}/models/third_party/mbm_fetch)
add_test(NAME cyclik_tool_check_whole_robot COMMAND sh -c
  "q='-0.959 1.486 1.623 -0.631 0.889 -0.514 -0.745';
   out=$(\"$0\" check \"$1/fetch.urdf\" --srdf \"$1/fetch.srdf\" --group arm --q $q 2>&1);
   rc=$?; printf '%s\\n' \"$out\";
   [ $rc -eq 0 ] && printf '%s' \"$out\" | grep -q 'IN COLLISION' &&
   printf '%s' \"$out\" | grep -q 'in contact: base_link / elbow_flex_link' &&
   printf '%s' \"$out\" | grep -q '87 of 162 disable_collisions pairs' &&
   printf '%s' \"$out\" | grep -q 'held: torso_lift_joint=0'"
  $<TARGET_FILE:cyclik_tool> ${_cyclik_fetch})
add_test(NAME cyclik_tool_check_hold_refused COMMAND sh -c
  "hold=shoulder_pan_joint=0.1;
   out=$(\"$0\" check \"$1/fetch.urdf\" --srdf \"$1/fetch.srdf\" --group arm --hold $hold 2>&1);
   rc=$?; printf '%s\\n' \"$out\";
   [ $rc -eq 1 ] && printf '%s' \"$out\" | grep -q \"shoulder_pan_joint.*on the chain\""
  $<TARGET_FILE:cyclik_tool> ${_cyclik_fetch})
set_tests_properties(cyclik_tool_check_whole_robot cyclik_tool_check_hold_refused
  PROPERTIES TIMEOUT 120)
