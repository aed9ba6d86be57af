#pragma once
/// \file averaging_observer.hpp
/// \brief Plugs the on-the-fly averaging of issue 4 (dem/averaging/averager.hpp) into the run loop as a
/// RunObserver: the big particle's force every step, the CV fields every `sample_every` steps, its state in
/// every checkpoint, /averaging and /summary written into the run file. With two threads or more the samples
/// are averaged on a worker thread while the run goes on (dem/averaging/averaging_worker.hpp; the same
/// results, bit for bit).
#include <memory>
#include <optional>
#include <string>

#include "dem/averaging/averager.hpp"
#include "dem/averaging/averaging_worker.hpp"
#include "dem/case/case_spec.hpp"
#include "dem/io/run_driver.hpp"

namespace ssdrag::dem::apps {

class AveragingObserver final : public io::RunObserver {
 public:
  /// threads >= 2: average the samples on a worker thread (started at the first step).
  AveragingObserver(averaging::Config config, int threads)
      : averager_(std::make_unique<averaging::Averager>(std::move(config))), pipelined_(threads >= 2) {}

  /// The observer for a case, or nullopt when the case has nothing to average (no [averaging], no [big] or no
  /// free particle). Throws (CaseError, InvalidArgument) for invalid averaging options: call before the run.
  [[nodiscard]] static std::optional<AveragingObserver> for_case(const CaseSpec& c, int threads);

  [[nodiscard]] const averaging::Config& config() const { return averager_->config(); }
  [[nodiscard]] std::string name() const override { return averaging::checkpoint_section; }
  void start(const CaseSpec&, const BuiltCase&, const io::EngineView&) override {}
  void after_step(std::uint64_t step, const io::EngineView& sim) override;
  // save, restore and write first wait for the worker (and rethrow its error): they read the whole state.
  [[nodiscard]] std::vector<std::byte> save() const override {
    if (worker_) worker_->drain();
    return averager_->save_state();
  }
  void restore(const std::vector<std::byte>& state) override {
    if (worker_) worker_->drain();
    averager_->restore_state(state);
  }
  void write(std::int64_t h5_file) override {
    if (worker_) worker_->drain();
    averager_->write(h5_file);
  }

 private:
  /// On the heap: the worker holds a reference to it, which a move of the observer must not invalidate.
  std::unique_ptr<averaging::Averager> averager_;
  static constexpr std::size_t kLaterSamples = 8;
  bool pipelined_ = false;
  ParticleState near_;  ///< the last sample (one thread): its buffers take the next one
  std::unique_ptr<averaging::AveragingWorker> worker_;  ///< declared last: joins before averager_ goes
};

}  // namespace ssdrag::dem::apps
