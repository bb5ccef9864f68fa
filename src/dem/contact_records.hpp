#pragma once
// Contact records for summary.json: each contact's ContactHistory (contact_law.hpp) is kept up to
// date while it touches (record_touch), and folded into one ContactRecord per pair when the pair
// leaves the neighbour list or when the records are asked for (fold_history). Nothing throws.
#include <algorithm>
#include <map>
#include <utility>

#include "dem/contact_law.hpp"

namespace shearperm::dem {

struct ContactRecord {
  int i = 0, j = 0;  // j < 0: plane -1 - j
  double first_time = -1, duration = 0, max_overlap = 0, max_normal_force = 0;
};

/// Records by (i, j) in the World's numbering.
using ContactRecords = std::map<std::pair<int, int>, ContactRecord>;

/// Keeps the record of a touching contact up to date.
inline void record_touch(ContactHistory& h, double overlap, double normal_force, double time, double dt) {
  if (h.first_time < 0) h.first_time = time;
  h.duration += dt;
  h.max_overlap = std::max(h.max_overlap, overlap);
  h.max_normal_force = std::max(h.max_normal_force, normal_force);
}

/// Adds one stretch of a pair's contact history (nothing if it never touched) to its record.
inline void fold_history(ContactRecords& records, int i, int j, const ContactHistory& h) {
  if (h.first_time < 0) return;
  ContactRecord& r = records[{i, j}];
  r.i = i, r.j = j;
  r.first_time = r.first_time < 0 ? h.first_time : std::min(r.first_time, h.first_time);
  r.duration += h.duration;
  r.max_overlap = std::max(r.max_overlap, h.max_overlap);
  r.max_normal_force = std::max(r.max_normal_force, h.max_normal_force);
}

}  // namespace shearperm::dem
