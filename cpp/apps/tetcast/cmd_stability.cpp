// `tetcast stability [--algorithm A ...] [--set KEY=VALUE ...] [--memory-limit 8G] [--skip-large]
// --out FILE.csv`: every stability case (cpp/src/stability/stability_cases.h) through the given
// renderers (default: every available one), one CSV row per case and renderer. A case whose
// memory estimate exceeds the limit is a "refused" row, not a crash.
#include <algorithm>
#include <cstdio>

#include "commands.h"
#include "core/atomic_file.h"
#include "render/frame/memory_estimate.h"
#include "render/frame/registry.h"
#include "stability/stability_cases.h"

namespace tetcast::cli {

void AddStabilityCommand(CLI::App& app, Action& action) {
  auto* c = app.add_subcommand("stability", "Run the numerical-stability cases and write a CSV table");
  static std::vector<std::string> algorithms, overrides, only;
  static std::string out, memory_limit;
  static bool skip_large = false;
  c->add_option("--algorithm", algorithms, "Renderer (repeatable; default: every available one but Teste)");
  c->add_option("--case", only, "Only this case (repeatable)");
  c->add_option("--set", overrides, "Top-level scene override KEY=VALUE, e.g. precision=double");
  c->add_option("--out", out, "CSV file")->required();
  c->add_option("--memory-limit", memory_limit,
                "Refuse (a row marked refused) a case whose estimated bytes exceed this, e.g. 4G "
                "(default: 8 GiB or half of MemTotal)");
  c->add_flag("--skip-large", skip_large, "Leave out the large cases (the 16384 x 16384 image)");
  c->callback([&action] {
    action = [] {
      const std::size_t limit = memory_limit.empty() ? DefaultMemoryLimit() : ParseByteSize(memory_limit, "--memory-limit");
      std::vector<std::string> algos = algorithms;
      if (algos.empty())
        for (const auto& r : Renderers())
          // Teste pins EVF-Ray to its entry tet (a wrong image by design, for the cache study).
          if (r.name != "reference" && r.name != "evfray-teste" && IsAvailable(r.name)) algos.push_back(r.name);
      std::string csv = StabilityCsvHeader() + "\n";
      for (const auto& sc : StabilityCases()) {
        if (!only.empty() && std::find(only.begin(), only.end(), sc.name) == only.end()) continue;
        if (skip_large && sc.large) continue;
        for (const auto& a : algos) {
          const StabilityResult r = RunStabilityCase(sc, a, overrides, limit);
          const std::string verdict = r.refused      ? "refused: " + r.failure
                                      : !r.completed ? "failed: " + r.failure
                                                     : (r.agrees ? "agrees" : "differs");
          std::fprintf(stderr, "tetcast stability: %-22s %-13s %s\n", sc.name.c_str(), a.c_str(), verdict.c_str());
          csv += StabilityCsvRow(r) + "\n";
        }
      }
      WriteTextAtomically(out, csv);
      return 0;
    };
  });
}

}  // namespace tetcast::cli
