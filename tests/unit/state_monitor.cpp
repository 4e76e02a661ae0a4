// The run's stability diagnostics (host/core/state_monitor.hpp) on the engine: a planted NaN or negative celerity in
// a grid's state stops it at the next sample with the node named; the peak Courant number is the largest of the
// samples, found where and when it was planted.
#include <gtest/gtest.h>

#include <cmath>

#include "host/core/nest_tree.hpp"
#include "host/core/state_monitor.hpp"

namespace {

using namespace scarp;

// A flume of 20 nodes 1 m apart, 1 m of still water; `plant` changes the initial state.
std::unique_ptr<NestTree> flume(const std::function<void(State&)>& plant) {
  NestTree::GridSetup s;
  s.name = "flume";
  s.grid.path = "flume.nc";
  s.grid.nx = 20;
  s.grid.ny = 1;
  for (int i = 0; i < 20; ++i) s.grid.x.push_back(i);
  s.grid.y = {0.0};
  s.grid.dep.assign(20, 1.0);
  s.dt = 0.1;
  s.min_flow_depth_m = 0.001;
  const Grid grid = s.grid;
  s.initial_state = [grid, plant](double) {
    State st = make_state(grid, std::vector<double>(20, 0.0), std::vector<double>(20, 0.0), std::vector<double>(20, 0.0),
                          0.001);
    plant(st);
    return st;
  };
  std::vector<NestTree::GridSetup> setups;
  setups.push_back(std::move(s));
  return std::make_unique<NestTree>(std::move(setups), 0.0);
}

struct Found {
  int grid = -1;
  long long node = -1;
  std::string what;
  double t = -1;
  std::vector<std::string> warnings;
};

Found monitor_run(NestTree& tree, long every, long steps) {
  Found f;
  StateMonitor m(
      tree, every, [&](const std::string& w) { f.warnings.push_back(w); },
      [&](int g, long long node, const char* what, double t) {
        f.grid = g;
        f.node = node;
        f.what = what;
        f.t = t;
      });
  tree.add_sink(&m);
  NestTree::Loop loop;
  loop.steps = steps;
  loop.stop_requested = [&] { return f.node >= 0; };
  tree.run(loop);
  return f;
}

TEST(StateMonitor, PlantedNanStopsAtTheNextSampleWithTheNode) {
  auto tree = flume([](State& s) { s.xvel[7] = NAN; });
  const Found f = monitor_run(*tree, 5, 100);
  EXPECT_EQ(f.grid, 0);
  EXPECT_EQ(f.node, 7);  // the sample at the start; a NaN spreads, so the first one is where it was planted
  EXPECT_EQ(f.what, "is not finite");
  EXPECT_EQ(f.t, 0.0);
  EXPECT_EQ(tree->steps(0), 0);  // stopped before the first step
}

TEST(StateMonitor, PlantedNegativeCelerityIsANegativeFlowDepth) {
  auto tree = flume([](State& s) { s.cel[12] = -0.5; });
  const Found f = monitor_run(*tree, 1, 10);
  EXPECT_EQ(f.node, 12);
  EXPECT_EQ(f.what, "has a negative flow depth (celerity < 0)");
}

TEST(StateMonitor, FirstUnsoundNodeIsTheFirstInMemoryOrder) {
  State s;
  s.resize(10);
  EXPECT_EQ(first_unsound_node(s).node, -1);
  s.yvel[6] = INFINITY;
  s.cel[4] = -1;
  EXPECT_EQ(first_unsound_node(s).node, 4);
}

// A flow of 5 m/s at node 10 (Courant (5 + sqrt(g)) x 0.1 = 0.81): the peak of the samples is there, at the start.
TEST(StateMonitor, PeakCourantNumberWhereAndWhen) {
  auto tree = flume([](State& s) { s.xvel[10] = 5.0; });
  std::vector<std::string> warnings;
  StateMonitor m(tree.operator*(), 3, [&](const std::string& w) { warnings.push_back(w); },
                 [](int, long long, const char*, double) { FAIL() << "the state is sound"; });
  tree->add_sink(&m);
  NestTree::Loop loop;
  loop.steps = 30;
  tree->run(loop);
  EXPECT_EQ(m.samples(), 11);  // the start and every 3rd of 30 steps
  EXPECT_NEAR(m.peak(0).courant.value, (5.0 + std::sqrt(9.8000001907348633)) * 0.1, 1e-12);
  EXPECT_EQ(m.peak(0).courant.i, 10);
  EXPECT_EQ(m.peak(0).t, 0.0);
  EXPECT_TRUE(warnings.empty());
}

}  // namespace
