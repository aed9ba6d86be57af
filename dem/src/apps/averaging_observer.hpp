#pragma once
/// \file averaging_observer.hpp
/// \brief Plugs the on-the-fly averaging of issue 4 (dem/averaging/averager.hpp) into the run loop as a
/// RunObserver: the big particle's force every step, the CV fields every `sample_every` steps, its state in
/// every checkpoint, /averaging and /summary written into the run file.
#include <optional>
#include <string>

#include "dem/averaging/averager.hpp"
#include "dem/case/case_spec.hpp"
#include "dem/io/run_driver.hpp"

namespace ssdrag::dem::apps {

class AveragingObserver final : public io::RunObserver {
 public:
  explicit AveragingObserver(averaging::Config config) : averager_(std::move(config)) {}

  /// The observer for a case, or nullopt when the case has nothing to average (no [averaging], no [big] or no
  /// free particle). Throws (CaseError, InvalidArgument) for invalid averaging options: call before the run.
  [[nodiscard]] static std::optional<AveragingObserver> for_case(const CaseSpec& c);

  [[nodiscard]] std::string name() const override { return averaging::checkpoint_section; }
  void start(const CaseSpec&, const BuiltCase&, const io::EngineView&) override {}
  void after_step(std::uint64_t step, const io::EngineView& sim) override;
  [[nodiscard]] std::vector<std::byte> save() const override { return averager_.save_state(); }
  void restore(const std::vector<std::byte>& state) override { averager_.restore_state(state); }
  void write(std::int64_t h5_file) override { averager_.write(h5_file); }

 private:
  averaging::Averager averager_;
};

}  // namespace ssdrag::dem::apps
