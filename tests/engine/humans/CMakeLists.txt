target_sources(engine_tests PRIVATE
  cone_human_test.cc
  handoff_follower_test.cc
  key_human_test.cc
  key_script_test.cc
  vision_human_test.cc)
