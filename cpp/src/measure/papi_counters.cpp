#include "measure/papi_counters.h"

#include "measure/papi_counter_source.h"

namespace tetcast {

const std::vector<std::string>& PapiCounters::EventNames() {
  static const std::vector<std::string> names = {"PAPI_L1_DCM", "PAPI_L2_DCM", "PAPI_TOT_CYC", "PAPI_TOT_INS",
                                                 "PAPI_BR_MSP"};
  return names;
}

PapiCounters::PapiCounters() : PapiCounters(MakePapiCounterSource()) {}

PapiCounters::PapiCounters(std::unique_ptr<CounterSource> source) : source_(std::move(source)) {
  for (const auto& n : EventNames()) events_.push_back(Event{n, false, "", 0});
  const CounterSource::Opening opening = source_->Open();
  reason_ = opening.reason;
  if (opening.usable) {
    for (Event& e : events_) {
      const std::string failure = source_->Add(e.name);
      if (failure.empty()) {
        e.added = true;
        available_ = true;
      } else {
        e.missing_reason = failure;
        if (!reason_.empty()) e.missing_reason += " (" + reason_ + ")";
      }
    }
  }
  for (Event& e : events_)
    if (!e.added && e.missing_reason.empty()) e.missing_reason = reason_;
  if (!available_ && reason_.empty()) reason_ = "no PAPI event could be added";
}

PapiCounters::~PapiCounters() {
  if (running_) Stop();
}

void PapiCounters::LoseAll(const std::string& reason) {
  available_ = false;
  reason_ = reason;
  for (Event& e : events_) e.added = false, e.missing_reason = reason_;
}

void PapiCounters::Start() {
  if (!available_ || running_) return;
  const std::string failure = source_->Start();
  if (failure.empty()) running_ = true;
  else LoseAll(failure);
}

void PapiCounters::Stop() {
  if (!running_) return;
  std::vector<long long> values(events_.size(), 0);
  const std::string failure = source_->Stop(values);
  running_ = false;
  if (!failure.empty()) {
    LoseAll(failure);
    return;
  }
  // The source returns values in the order the events were added.
  std::size_t k = 0;
  for (Event& e : events_)
    if (e.added) e.value = values[k++];
}

nlohmann::json PapiCounters::ToJson() const {
  nlohmann::json j;
  j["available"] = available_;
  j["reason"] = available_ ? "" : reason_;
  j["events"] = nlohmann::json::object();
  for (const Event& e : events_) {
    if (e.added && available_) j["events"][e.name] = {{"value", e.value}};
    else j["events"][e.name] = {{"missing", e.missing_reason}};
  }
  return j;
}

}  // namespace tetcast
