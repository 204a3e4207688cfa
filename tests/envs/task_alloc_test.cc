// The no-allocation contract of TaskEpisode: after Reset, Step and RawObservation allocate nothing
// (a closed-loop runner steps them on its hot path).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bb/envs/noise.h"
#include "bb/envs/task.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

TEST(TaskAllocationTest, StepsAndRawObservationsAllocateNothing) {
  for (const std::string name : {"mountain-hike", "safe-nav"}) {
    for (const char* generator : {"uniform", "boundary"}) {
      const auto task = MakeTask(name, {{"flicker", "0.3"}, {"relative", "0.1"}},
                                 MakeNoiseGenerator(generator, {}));
      auto ep = task->NewEpisode();
      Vec action = Vec::Zero(task->actions().dim);
      for (int episode = 0; episode < 3; ++episode) {
        ep->Reset(1, episode);
        testing::AllocationScope scope;
        double total = 0;
        while (!ep->done()) {
          total += ep->RawObservation()(0);  // 0 when blanked
          // A goal-seeking action on the true position, so safe-nav reaches goals (and draws new
          // ones) inside the scope.
          action = 4.0 * (ep->context().target - ep->state().head(2));
          total += ep->Step(action).reward;
        }
        EXPECT_EQ(scope.count(), 0) << name << " " << generator;
        EXPECT_TRUE(std::isfinite(total));
      }
    }
  }
}

}  // namespace
}  // namespace bb
