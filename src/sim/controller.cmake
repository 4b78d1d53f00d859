# The CLF-ECBF-QP controller (src/sim/clf_qp_controller.*) and the walking controller of
# `stonewalk run` (src/sim/walking_controller.*) with the gait file reader it tracks in
# reference = "gait" (src/sim/gait_file.*); included by src/sim/CMakeLists.txt.
target_sources(stonewalk_sim PRIVATE ${CMAKE_CURRENT_LIST_DIR}/clf_qp_controller.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/walking_controller.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/walking_settings.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/planned_steps.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/gait_steps.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/pose_solver.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/centre_of_mass.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/gait_file.cc
                                     ${CMAKE_CURRENT_LIST_DIR}/gait_library.cc)
