// PapiCounters' reading path through a fake counter source: the values read land under their
// event names in the JSON, and every failure (unusable source, an event that cannot be added, a
// failing start or stop) is recorded as missing with its reason instead of stopping the run.
// The real PAPI source is only probed here (this machine's counters may be absent: that must be
// a recorded reason too, never a crash).
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>

#include "measure/papi_counters.h"

namespace tetcast {
namespace {

// Counts what it is told to: each added event reads a value of its own, fixed per name.
class FakeCounterSource final : public CounterSource {
 public:
  struct Script {
    Opening opening{true, ""};
    std::set<std::string> refuse;  // events whose Add fails
    std::string start_failure, stop_failure;
  };
  explicit FakeCounterSource(Script s, int* stops = nullptr) : s_(std::move(s)), stops_(stops) {}

  Opening Open() override { return s_.opening; }
  std::string Add(const std::string& event) override {
    if (s_.refuse.count(event)) return "fake_add: " + event + " is not countable here";
    added_.push_back(event);
    return "";
  }
  std::string Start() override { return s_.start_failure; }
  std::string Stop(std::vector<long long>& values) override {
    if (stops_) ++*stops_;
    if (!s_.stop_failure.empty()) return s_.stop_failure;
    EXPECT_GE(values.size(), added_.size()) << "room for a value per added event";
    for (std::size_t k = 0; k < added_.size(); ++k) values[k] = ValueOf(added_[k]);
    return "";
  }
  static long long ValueOf(const std::string& event) {  // distinct for every event name
    long long v = 0;
    for (char ch : event) v = v * 31 + ch;
    return v % 1000003;
  }

 private:
  Script s_;
  int* stops_;
  std::vector<std::string> added_;
};

PapiCounters With(const FakeCounterSource::Script& s, int* stops = nullptr) {
  return PapiCounters(std::make_unique<FakeCounterSource>(s, stops));
}

// A usable source with these failures scripted.
FakeCounterSource::Script Usable(std::set<std::string> refuse = {}, std::string start_failure = "",
                                 std::string stop_failure = "", std::string warning = "") {
  FakeCounterSource::Script s;
  s.opening.usable = true;
  s.opening.reason = std::move(warning);
  s.refuse = std::move(refuse);
  s.start_failure = std::move(start_failure);
  s.stop_failure = std::move(stop_failure);
  return s;
}

TEST(PapiCounters, ValuesReadAreWrittenUnderTheirEventNames) {
  // L2 refused, so the values of the events after it must come from the right slots.
  PapiCounters c = With(Usable({"PAPI_L2_DCM"}));
  c.Start();
  c.Stop();
  const nlohmann::json j = c.ToJson();
  EXPECT_EQ(j["available"], true);
  EXPECT_EQ(j["reason"], "");
  ASSERT_EQ(j["events"].size(), PapiCounters::EventNames().size());
  for (const std::string& e : PapiCounters::EventNames()) {
    SCOPED_TRACE(e);
    if (e == "PAPI_L2_DCM") {
      EXPECT_FALSE(j["events"][e].contains("value"));
      EXPECT_EQ(j["events"][e]["missing"], "fake_add: PAPI_L2_DCM is not countable here");
    } else {
      EXPECT_EQ(j["events"][e]["value"], FakeCounterSource::ValueOf(e));
    }
  }
  // Distinct values per event, so a value in the wrong slot could not pass.
  std::set<long long> values;
  for (const std::string& e : PapiCounters::EventNames()) values.insert(FakeCounterSource::ValueOf(e));
  EXPECT_EQ(values.size(), PapiCounters::EventNames().size());
}

TEST(PapiCounters, AnAddFailureCarriesTheSourcesWarning) {
  PapiCounters c = With(Usable({"PAPI_BR_MSP"}, "", "", "component disabled"));
  const nlohmann::json j = c.ToJson();
  EXPECT_EQ(j["events"]["PAPI_BR_MSP"]["missing"], "fake_add: PAPI_BR_MSP is not countable here (component disabled)");
}

TEST(PapiCounters, AnUnusableSourceRecordsItsReasonForEveryEvent) {
  FakeCounterSource::Script unusable;
  unusable.opening = {false, "no counters in this VM"};
  PapiCounters c = With(unusable);
  c.Start();  // no-ops, not crashes
  c.Stop();
  const nlohmann::json j = c.ToJson();
  EXPECT_EQ(j["available"], false);
  EXPECT_EQ(j["reason"], "no counters in this VM");
  for (const std::string& e : PapiCounters::EventNames()) EXPECT_EQ(j["events"][e]["missing"], "no counters in this VM");
}

TEST(PapiCounters, NoEventAddedIsUnavailableWithAReason) {
  std::set<std::string> all(PapiCounters::EventNames().begin(), PapiCounters::EventNames().end());
  PapiCounters c = With(Usable(all));
  const nlohmann::json j = c.ToJson();
  EXPECT_EQ(j["available"], false);
  EXPECT_EQ(j["reason"], "no PAPI event could be added");
}

TEST(PapiCounters, AFailingStartIsRecordedAsMissing) {
  int stops = 0;
  PapiCounters c = With(Usable({}, "fake_start: not permitted"), &stops);
  c.Start();
  c.Stop();
  const nlohmann::json j = c.ToJson();
  EXPECT_EQ(j["available"], false);
  EXPECT_EQ(j["reason"], "fake_start: not permitted");
  for (const std::string& e : PapiCounters::EventNames()) EXPECT_EQ(j["events"][e]["missing"], "fake_start: not permitted");
  EXPECT_EQ(stops, 0) << "nothing to stop after a failed start";
}

TEST(PapiCounters, AFailingReadIsRecordedAsMissing) {
  int stops = 0;
  PapiCounters c = With(Usable({}, "", "fake_stop: counters lost"), &stops);
  c.Start();
  c.Stop();
  const nlohmann::json j = c.ToJson();
  EXPECT_EQ(stops, 1);
  EXPECT_EQ(j["available"], false);
  EXPECT_EQ(j["reason"], "fake_stop: counters lost");
  for (const std::string& e : PapiCounters::EventNames()) {
    EXPECT_FALSE(j["events"][e].contains("value")) << e;
    EXPECT_EQ(j["events"][e]["missing"], "fake_stop: counters lost") << e;
  }
}

TEST(PapiCounters, CountingStillRunningIsStoppedOnDestruction) {
  int stops = 0;
  {
    PapiCounters c = With(Usable(), &stops);
    c.Start();
  }
  EXPECT_EQ(stops, 1);
}

// The real source on whatever this machine has: either values or a reason for each event.
TEST(PapiCounters, TheRealSourceGivesValuesOrReasons) {
  PapiCounters c;
  c.Start();
  volatile double x = 0;
  for (int i = 0; i < 100000; ++i) x = x + i * 0.5;
  c.Stop();
  const nlohmann::json j = c.ToJson();
  if (j["available"] == false) {
    EXPECT_FALSE(j["reason"].get<std::string>().empty());
  }
  for (const std::string& e : PapiCounters::EventNames()) {
    SCOPED_TRACE(e);
    ASSERT_TRUE(j["events"].contains(e));
    const bool has_value = j["events"][e].contains("value");
    EXPECT_NE(has_value, j["events"][e].contains("missing"));
    if (!has_value) {
      EXPECT_FALSE(j["events"][e]["missing"].get<std::string>().empty());
    }
  }
}

}  // namespace
}  // namespace tetcast
