// `gravida cohort SPEC.json -o DIR`: a dosimetry study's variants (gestational age x presentation
// x posture x fat x body size ...) as a parameter grid over a base scene, expanded into one scene
// per variant (DIR/scenes/NAME.json, each checked as `gravida build` checks it), with a Snakefile
// whose `build` rule runs `gravida build` for each and its config.yaml (docs/cohort.md). Snakemake
// runs it on this machine (--cores N) or on a cluster through its executor profiles; the builds
// share one cache (DIR/models/.gravida-cache), so variants that differ late share their early
// stages.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace gravida
{

struct CohortJob
{
  std::filesystem::path spec;
  std::filesystem::path outputFolder;
  /// The program the Snakefile calls; default: this one (its absolute path).
  std::filesystem::path program;
};

struct CohortVariant
{
  std::string name;
  std::vector<std::string> settings; ///< the grid's KEY=VALUE of this variant
};

/// Expands and writes (scenes first, then config.yaml and the Snakefile, each atomically). Throws
/// SceneError naming the spec (or the variant) and the key for a bad spec or a variant that is
/// not a valid scene; nothing is written then.
std::vector<CohortVariant> runCohortJob(const CohortJob& job, std::ostream& log);

} // namespace gravida
