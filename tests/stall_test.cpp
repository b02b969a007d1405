// Stall detection and escape (src/stall.cpp), through whole runs.
#include <formation/run.hpp>
#include <formation/world_loader.hpp>

#include <gtest/gtest.h>

#include "test_files.hpp"

namespace {

formation::Summary run(const std::string& yaml) { return formation::run_world(formation::load_world_string(yaml)); }

formation::Summary shipped(const std::string& name) {
  return formation::run_world(formation::load_world_file(std::string(FORMATION_WORLDS_DIR) + "/" + name + ".yaml"));
}

}  // namespace

TEST(Stall, ALeaderThatCannotMoveStallsAfterExactlyTheStallTime) {
  // No goal pull: the leader sits still 10 m from the goal from step 0.
  const auto s = run("time: {dt: 0.01, duration: 10}\ngoal: {position: [10, 0]}\ncontroller: {goal_gain: 0}\n"
                     "robots:\n  - {position: [0, 0], leader: true}\nstall: {speed: 0.02, time: 2.5}\n");
  ASSERT_TRUE(s.stall);
  EXPECT_DOUBLE_EQ(s.stall->at, 2.5);
  EXPECT_EQ(s.stall->position, formation::Vec2(0, 0));
  EXPECT_EQ(s.stall->stalls, 4);  // at 2.5, 5, 7.5 and 10 s
  EXPECT_EQ(s.stall->escapes, 0);
}

TEST(Stall, AMovingLeaderAndOneAtTheGoalDoNotStall) {
  EXPECT_FALSE(run("time: {dt: 0.01, duration: 20}\ngoal: {position: [30, 0]}\ncontroller: {goal_gain: 0.05}\n"
                   "robots:\n  - {position: [0, 0], leader: true}\n")
                   .stall);
  // Resting within the goal tolerance is not a stall.
  EXPECT_FALSE(run("time: {dt: 0.01, duration: 20}\ngoal: {position: [0.3, 0], tolerance: 0.5}\ncontroller: {goal_gain: 0}\n"
                   "robots:\n  - {position: [0, 0], leader: true}\n")
                   .stall);
}

TEST(Stall, TheTrapHoldsWithoutAnEscape) {
  const auto s = shipped("strategies/trap");
  ASSERT_TRUE(s.stall);
  EXPECT_FALSE(s.reached_goal);
  EXPECT_GT(s.final_goal_distance, 15);
  EXPECT_GT(s.stall->stalls, 10);  // it stays stalled to the end
}

TEST(Stall, EachEscapeLeavesTheTrapForTheGoal) {
  for (const char* name : {"strategies/trap_random_walk", "strategies/trap_virtual_obstacle"}) {
    const auto s = shipped(name);
    ASSERT_TRUE(s.stall) << name;
    EXPECT_GT(s.stall->escapes, 0) << name;
    EXPECT_TRUE(s.reached_goal) << name;
    EXPECT_EQ(s.contacts_robot_robot + s.contacts_robot_obstacle, 0) << name;
    // The whole formation came along, not only the leader.
    EXPECT_LT(*s.max_follower_distance, 4) << name;
  }
}

TEST(Stall, RandomWalksComeFromTheSeed) {
  // Another seed draws other detours: the same world, seeds 1 and 2, leave the trap at other times.
  std::string yaml = formation::test::read(std::string(FORMATION_WORLDS_DIR) + "/strategies/trap_random_walk.yaml");
  const auto a = formation::run_world(formation::load_world_string(yaml));
  const auto again = formation::run_world(formation::load_world_string(yaml));
  yaml.replace(yaml.find("seed: 1"), 7, "seed: 2");
  const auto b = formation::run_world(formation::load_world_string(yaml));
  EXPECT_EQ(*a.time_to_goal, *again.time_to_goal);
  EXPECT_NE(*a.time_to_goal, *b.time_to_goal);
}
