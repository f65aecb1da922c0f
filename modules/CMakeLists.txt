# SPDX-License-Identifier: Apache-2.0
# modules: one folder per stage (perception, mapping, prediction, planning, control, mission),
# each a pure core plus a thin runtime wrapper, declared with flyco_library(). None exists yet.
add_subdirectory(mapping)
