target_sources(engine_tests PRIVATE
  deadlock_test.cc
  evaluation_test.cc
  handoff_trial_test.cc
  pose_tracking_test.cc
  trajectory_log_test.cc
  trial_test.cc)
