#include "delta/components/register_all.hpp"

#include "demo/bench_ping_pong.hpp"
#include "demo/pose_echo.hpp"
#include "demo/pose_source.hpp"

namespace delta::components {

void RegisterAll(runtime::ComponentRegistry& r) {
  r.Register<demo::PoseSource>("demo_pose_source", "publishes a pose moving on a circle (demo, tests)");
  r.Register<demo::PoseEcho>("demo_pose_echo", "republishes each received pose (demo, tests)");
  r.Register<demo::BenchPing>("bench_ping", "latency benchmark: sends pings, measures round trips");
  r.Register<demo::BenchPong>("bench_pong", "latency benchmark: answers pings");
}

}  // namespace delta::components
