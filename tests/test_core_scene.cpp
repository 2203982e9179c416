#include <gtest/gtest.h>
#include "core/Scene.hpp"
TEST(Scene, LoadsSeed) { auto s = flexlink::load_scene(FLEXLINK_SOURCE_DIR "/input/vesal_fourbar.yaml"); EXPECT_EQ(s.steps, 30); }
