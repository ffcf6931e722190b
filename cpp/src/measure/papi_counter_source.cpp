#include "measure/papi_counter_source.h"

#ifdef TETCAST_HAVE_PAPI
#include <papi.h>
#endif

namespace tetcast {
namespace {

#ifdef TETCAST_HAVE_PAPI

class PapiCounterSource final : public CounterSource {
 public:
  ~PapiCounterSource() override {
    if (event_set_ >= 0) {
      PAPI_cleanup_eventset(event_set_);
      PAPI_destroy_eventset(&event_set_);
    }
  }

  Opening Open() override {
    Opening o;
    const int v = PAPI_library_init(PAPI_VER_CURRENT);
    if (v != PAPI_VER_CURRENT) {
      o.reason = v > 0 ? "PAPI library version mismatch" : std::string("PAPI_library_init: ") + PAPI_strerror(v);
      return o;
    }
    // A disabled CPU component (a VM without perf_event) still lets an event set be made; its
    // reason explains why every event then fails to be added.
    const PAPI_component_info_t* cpu = PAPI_get_component_info(0);
    if (cpu && cpu->disabled) o.reason = std::string("CPU counter component disabled: ") + cpu->disabled_reason;
    const int rc = PAPI_create_eventset(&event_set_);
    if (rc != PAPI_OK) {
      if (o.reason.empty()) o.reason = std::string("PAPI_create_eventset: ") + PAPI_strerror(rc);
      event_set_ = -1;
      return o;
    }
    o.usable = true;
    return o;
  }

  std::string Add(const std::string& event) override {
    const int rc = PAPI_add_named_event(event_set_, event.c_str());
    return rc == PAPI_OK ? "" : std::string("PAPI_add_named_event: ") + PAPI_strerror(rc);
  }

  std::string Start() override {
    const int rc = PAPI_start(event_set_);
    return rc == PAPI_OK ? "" : std::string("PAPI_start: ") + PAPI_strerror(rc);
  }

  std::string Stop(std::vector<long long>& values) override {
    const int rc = PAPI_stop(event_set_, values.data());
    return rc == PAPI_OK ? "" : std::string("PAPI_stop: ") + PAPI_strerror(rc);
  }

 private:
  int event_set_ = -1;
};

#else  // built without PAPI

class PapiCounterSource final : public CounterSource {
 public:
  Opening Open() override { return {false, "tetcast was built without PAPI (libpapi-dev not found)"}; }
  std::string Add(const std::string&) override { return "built without PAPI"; }
  std::string Start() override { return "built without PAPI"; }
  std::string Stop(std::vector<long long>&) override { return "built without PAPI"; }
};

#endif

}  // namespace

std::unique_ptr<CounterSource> MakePapiCounterSource() { return std::make_unique<PapiCounterSource>(); }

}  // namespace tetcast
