#pragma once
// A shear run directory's layout (docs/formats.md, "Shear run directory"): the one place that
// knows its file names. Every writer and reader of a run (the shear's phases, `micro`, the
// campaign) asks a RunDir for its paths.
//   sparse.csv scene.json compaction.bin (while compacting) compaction.json packing.csv
//   checkpoint.bin (while shearing) history.csv snapshots/strain_S.csv|.vtp snapshots/contacts_S.csv
//   profiles.csv fabric.csv band.json summary.json
#include <filesystem>
#include <string>
#include <vector>

namespace shearperm::shear {

class RunDir {
public:
  explicit RunDir(std::filesystem::path root) : root_(std::move(root)) {}
  const std::filesystem::path& root() const { return root_; }

  std::filesystem::path sparse() const { return root_ / "sparse.csv"; }
  std::filesystem::path scene() const { return root_ / "scene.json"; }
  std::filesystem::path compaction_checkpoint() const { return root_ / "compaction.bin"; }
  std::filesystem::path compaction() const { return root_ / "compaction.json"; }
  std::filesystem::path packing() const { return root_ / "packing.csv"; }
  std::filesystem::path checkpoint() const { return root_ / "checkpoint.bin"; }
  std::filesystem::path history() const { return root_ / "history.csv"; }
  std::filesystem::path profiles() const { return root_ / "profiles.csv"; }
  std::filesystem::path profile_history() const { return root_ / "profile_history.csv"; }
  std::filesystem::path fabric() const { return root_ / "fabric.csv"; }
  std::filesystem::path band() const { return root_ / "band.json"; }
  std::filesystem::path summary() const { return root_ / "summary.json"; }
  std::filesystem::path snapshots() const { return root_ / "snapshots"; }

  /// snapshots/strain_S.csv, S the nominal strain with three decimals (the grains).
  std::filesystem::path snapshot(double strain) const { return snapshot_file("strain", strain, "csv"); }
  std::filesystem::path snapshot_vtp(double strain) const { return snapshot_file("strain", strain, "vtp"); }
  std::filesystem::path contacts(double strain) const { return snapshot_file("contacts", strain, "csv"); }
  /// The nominal strains of the grain snapshots present, ascending. Throws InputError (one line)
  /// when there is no snapshots/ folder.
  std::vector<double> snapshot_strains() const;

  /// Creates the directory; throws InputError naming it when it cannot.
  void create() const;
  /// "0.020": the label of a snapshot strain.
  static std::string label(double strain);

private:
  std::filesystem::path snapshot_file(const std::string& kind, double strain, const std::string& ext) const;
  std::filesystem::path root_;
};

}  // namespace shearperm::shear
