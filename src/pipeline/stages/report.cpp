// The report stage: OUT/report/index.html from OUT/'s files (report/, run by the caller). It reads
// every table the campaign writes, so each stage that writes one is its input; its code is the
// report generator's own sources (hashed when it runs, as the generator is read from the tree).
#include "pipeline/stages/common.hpp"

namespace shearperm::pipeline {

Stage report_stage() {
  StageDecl d{"report", {"shear", "band", "cells", "upscale", "kc", "rev", "block", "specimen", "crosschecks", "calibrate", "results"}, {}, {"report"}, {"report/index.html"}};
  return {d, [](Context& c) {
            c.request.run_report(c.request.out);
            return JobCounts{1, 0};
          }};
}

}  // namespace shearperm::pipeline
