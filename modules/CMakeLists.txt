# SPDX-License-Identifier: Apache-2.0
# modules: one folder per stage (perception, mapping, prediction, planning, control, mission, delivery),
# each a pure core plus a thin runtime wrapper, declared with flyco_library().
add_subdirectory(common)
add_subdirectory(mapping)
add_subdirectory(perception)
add_subdirectory(planning)
add_subdirectory(control)
add_subdirectory(prediction)
add_subdirectory(mission)
add_subdirectory(delivery)
