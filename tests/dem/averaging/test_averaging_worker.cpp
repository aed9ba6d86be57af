/// \file test_averaging_worker.cpp
/// \brief The averager on a worker thread (AveragingWorker): the state it leaves is the one the same calls
/// made serially leave, byte for byte, whatever the queue depth (0: the caller computes every sample's sums),
/// at the end and mid-run (checkpoints); who computes a sample follows the queue; the averager's errors reach
/// the run loop.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "dem/averaging/averager.hpp"
#include "dem/averaging/averaging_worker.hpp"
#include "ssdrag/error.hpp"
#include "synthetic.hpp"

namespace av = ssdrag::dem::averaging;
namespace sy = synthetic;

namespace {

TEST(AveragingWorker, LeavesTheStateOfTheSerialCallsForAnyQueueDepth) {
  av::Averager serial(sy::config());
  sy::feed(serial, 1, sy::steps);
  const std::vector<std::byte> expected = serial.save_state();
  ASSERT_GT(serial.series().sample_step.size(), 50u);  // the feed samples: the worker has samples to average
  const std::size_t samples = serial.series().sample_step.size();
  for (const std::size_t depth : {0u, 1u, 3u, 16u}) {
    av::Averager threaded(sy::config());
    {
      av::AveragingWorker worker(threaded, depth);
      sy::feed(worker, 1, sy::steps);
      worker.drain();
      if (depth == 0) {
        EXPECT_EQ(worker.samples_computed_by_caller(), samples);
      }
      std::printf("  queue depth %zu: %zu of %zu samples computed by the caller\n", depth,
                  worker.samples_computed_by_caller(), samples);
    }
    EXPECT_EQ(threaded.save_state(), expected) << "queue depth " << depth;
    const av::Results a = serial.results(), b = threaded.results();
    ASSERT_EQ(a.F_dem.size(), b.F_dem.size());
    for (std::size_t k = 0; k < a.F_dem.size(); ++k) EXPECT_EQ(a.F_dem[k], b.F_dem[k]) << k;
  }
}

/// Feeds a worker its samples as functions it calls itself (add_sample_later), as the fast engine does.
struct LaterSink {
  av::AveragingWorker& worker;
  std::size_t taken_on_worker = 0;
  void add_step(std::uint64_t s, const ssdrag::dem::Vec3& f, std::size_t c) { worker.add_step(s, f, c); }
  void add_sample(std::uint64_t s, ssdrag::dem::ParticleState p) {
    worker.add_sample_later(s, [this, p = std::move(p), caller = std::this_thread::get_id()] {
      if (std::this_thread::get_id() != caller) ++taken_on_worker;
      return p;
    });
  }
};

TEST(AveragingWorker, SamplesTheWorkerTakesItselfLeaveTheStateOfTheSerialCalls) {
  av::Averager serial(sy::config());
  sy::feed(serial, 1, sy::steps);
  const std::vector<std::byte> expected = serial.save_state();
  const std::size_t samples = serial.series().sample_step.size();
  for (const std::size_t depth : {0u, 1u, 8u}) {  // 0: one at a time, like 1
    av::Averager threaded(sy::config());
    std::size_t on_worker = 0;
    {
      av::AveragingWorker worker(threaded, depth);
      LaterSink sink{worker};
      sy::feed(sink, 1, sy::steps);
      worker.drain();
      on_worker = sink.taken_on_worker;
      EXPECT_EQ(worker.samples_computed_by_caller(), 0u) << depth;
    }
    EXPECT_EQ(on_worker, samples) << "every sample taken on the worker, queue depth " << depth;
    EXPECT_EQ(threaded.save_state(), expected) << "queue depth " << depth;
  }
}

TEST(AveragingWorker, AnErrorTakingASampleReachesTheRunLoop) {
  av::Averager threaded(sy::config());
  av::AveragingWorker worker(threaded);
  worker.add_step(1, {}, 0);
  worker.add_sample_later(100, []() -> ssdrag::dem::ParticleState {
    throw ssdrag::InvalidArgument("the sample could not be taken");
  });
  try {
    worker.drain();
    FAIL() << "drain() must rethrow the error of the sample's function";
  } catch (const ssdrag::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("could not be taken"), std::string::npos) << e.what();
  }
  EXPECT_THROW(worker.add_sample_later(200, [] { return sy::state(0); }), ssdrag::InvalidArgument);
  EXPECT_TRUE(threaded.series().sample_step.empty());
}

TEST(AveragingWorker, DrainMidRunGivesTheSerialCheckpointAndTheRunGoesOn) {
  av::Averager serial(sy::config());
  sy::feed(serial, 1, 4321);  // mid-bin, mid-window, after a sample
  const std::vector<std::byte> at_4321 = serial.save_state();
  sy::feed(serial, 4322, sy::steps);

  av::Averager threaded(sy::config());
  av::AveragingWorker worker(threaded, 2);
  sy::feed(worker, 1, 4321);
  worker.drain();
  EXPECT_EQ(threaded.save_state(), at_4321);  // what a checkpoint after step 4321 stores
  sy::feed(worker, 4322, sy::steps);
  worker.drain();
  EXPECT_EQ(threaded.save_state(), serial.save_state());
}

TEST(AveragingWorker, AnIdleWorkerTakesTheSampleABusyOneLeavesItToTheCaller) {
  av::Averager serial(sy::config());
  av::Averager threaded(sy::config());
  av::AveragingWorker worker(threaded, 1);
  for (std::uint64_t s = 1; s <= 300; ++s) {
    serial.add_step(s, {0.0, 0.0, 1.0e-3}, 1);
    worker.add_step(s, {0.0, 0.0, 1.0e-3}, 1);
  }
  serial.add_sample(300, sy::state(3));
  worker.drain();  // idle: the next sample is the worker's
  worker.add_sample(300, sy::state(3));
  EXPECT_EQ(worker.samples_computed_by_caller(), 0u);
  worker.drain();
  // Three samples in a row without waiting: the first goes to the worker (idle), so at most two are left to
  // the caller, whatever the timing.
  for (std::uint64_t s = 301; s <= 600; ++s) {
    serial.add_step(s, {0.0, 0.0, 2.0e-3}, 2);
    worker.add_step(s, {0.0, 0.0, 2.0e-3}, 2);
    if (s % 100 == 0) {
      serial.add_sample(s, sy::state(4));
      worker.add_sample(s, sy::state(4));
    }
  }
  EXPECT_LE(worker.samples_computed_by_caller(), 2u);
  worker.drain();
  EXPECT_EQ(threaded.save_state(), serial.save_state());
}

TEST(AveragingWorker, TheAveragersErrorReachesTheRunLoop) {
  // The averager refuses a step that is not after the last one; on the worker that surfaces at drain().
  av::Averager direct(sy::config());
  direct.add_step(10, {}, 0);
  EXPECT_THROW(direct.add_step(5, {}, 0), ssdrag::InvalidArgument);
  EXPECT_THROW(direct.add_sample_sums(100, std::vector<double>(3)), ssdrag::InvalidArgument);  // wrong size

  av::Averager threaded(sy::config());
  av::AveragingWorker worker(threaded);
  worker.add_step(10, {}, 0);
  worker.add_step(5, {}, 0);
  try {
    worker.drain();
    FAIL() << "drain() must rethrow the averager's error";
  } catch (const ssdrag::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("step 5 given after step 10"), std::string::npos) << e.what();
  }
  // Later calls are refused with the same error, and nothing more is applied.
  EXPECT_THROW(worker.add_sample(100, sy::state(0)), ssdrag::InvalidArgument);
  EXPECT_THROW(worker.drain(), ssdrag::InvalidArgument);
  EXPECT_TRUE(threaded.series().sample_step.empty());
}

TEST(AveragingWorker, ASampleOutOfOrderReachesTheRunLoop) {
  // The averager refuses a sample not after the last one, whoever computed its sums (queue depth 0: the
  // caller; 1: the worker); on the worker that surfaces at drain().
  for (const std::size_t depth : {0u, 1u}) {
    av::Averager threaded(sy::config());
    av::AveragingWorker worker(threaded, depth);
    worker.add_step(1, {}, 0);
    worker.add_sample(200, sy::state(0));
    worker.drain();
    worker.add_sample(100, sy::state(0));
    try {
      worker.drain();
      FAIL() << "drain() must rethrow the averager's error (queue depth " << depth << ")";
    } catch (const ssdrag::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("sample at step 100 given after the sample at step 200"),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(threaded.series().sample_step, (std::vector<std::uint64_t>{200}));
  }
}

}  // namespace
