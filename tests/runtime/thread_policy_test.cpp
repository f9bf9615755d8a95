#include "delta/runtime/thread_policy.hpp"

#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include "delta/runtime/error.hpp"

namespace delta::runtime {
namespace {

using ::testing::HasSubstr;

// Runs fn on a fresh thread (the policy must not stick to the test runner's thread).
template <class F>
void OnThread(F&& fn) {
  std::thread t(std::forward<F>(fn));
  t.join();
}

TEST(ThreadPolicyTest, FifoPriorityAndAffinityAreApplied) {
  OnThread([] {
    ThreadPolicy p;
    p.rt_priority = 5;
    p.cpus = {0};
    if (geteuid() != 0) {
      // Without privileges the request fails loudly instead of running at normal priority.
      p.cpus.clear();
      try {
        ApplyThreadPolicy(p, "executor 'x/control'");
        int policy = 0;
        sched_param sp{};
        pthread_getschedparam(pthread_self(), &policy, &sp);
        EXPECT_EQ(policy, SCHED_FIFO) << "granted by an rtprio limit";
      } catch (const ConfigError& e) {
        EXPECT_THAT(e.what(), HasSubstr("executor 'x/control': cannot set SCHED_FIFO priority 5"));
      }
      return;
    }
    ApplyThreadPolicy(p, "executor 'x/control'");
    int policy = 0;
    sched_param sp{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &sp), 0);
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(sp.sched_priority, 5);
    cpu_set_t set;
    ASSERT_EQ(pthread_getaffinity_np(pthread_self(), sizeof set, &set), 0);
    EXPECT_EQ(CPU_COUNT(&set), 1);
    EXPECT_TRUE(CPU_ISSET(0, &set));
  });
}

TEST(ThreadPolicyTest, OfflineCpuAndBadPriorityAreErrorsNamingTheExecutor) {
  OnThread([] {
    ThreadPolicy p;
    p.cpus = {1000};  // no such CPU here
    try {
      ApplyThreadPolicy(p, "executor 'x/control'");
      ADD_FAILURE() << "CPU 1000 accepted";
    } catch (const ConfigError& e) {
      EXPECT_THAT(e.what(), HasSubstr("executor 'x/control': cannot run on cpus [1000]"));
    }
    ThreadPolicy q;
    q.rt_priority = 0;
    EXPECT_THROW(ApplyThreadPolicy(q, "executor 'x/control'"), ConfigError);
    int policy = -1;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    EXPECT_EQ(policy, SCHED_OTHER) << "a refused policy leaves the thread as it was";
  });
}

TEST(ThreadPolicyTest, EmptyPolicyChangesNothing) {
  OnThread([] {
    cpu_set_t before, after;
    pthread_getaffinity_np(pthread_self(), sizeof before, &before);
    ApplyThreadPolicy(ThreadPolicy{}, "executor 'x/control'");
    pthread_getaffinity_np(pthread_self(), sizeof after, &after);
    EXPECT_TRUE(CPU_EQUAL(&before, &after));
    int policy = -1;
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    EXPECT_EQ(policy, SCHED_OTHER);
  });
}

}  // namespace
}  // namespace delta::runtime
