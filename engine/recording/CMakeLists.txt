# Recording a trial: its actors per step, the frames of each view and the
# composite, PNG sequences and video; and the person's rendered sight.
evacsim_library(evacsim_recording engine/recording
  frame_sequence.cc
  rendered_sight.cc
  trial_actors.cc
  trial_renderer.cc)
target_link_libraries(evacsim_recording
  PUBLIC evacsim_render evacsim_sim evacsim_humans evacsim_perception
  PRIVATE evacsim_common evacsim_pictures opencv_imgcodecs)
