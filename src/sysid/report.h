// Outputs of `tacsim sysid`: DIR/model.yaml (src/vehicle/plant_model.h format, the file tactics
// load), DIR/sysid.json (every figure) and a gnuplot PNG per axis of the measured vs the model
// response, in the style of thesis figure 3.1.
#ifndef TACSIM_SRC_SYSID_REPORT_H_
#define TACSIM_SRC_SYSID_REPORT_H_

#include <string>
#include <vector>

#include "src/vehicle/plant_model.h"
#include "src/sysid/experiment.h"
#include "src/sysid/identify.h"

namespace tacsim::sysid {

struct AxisResult {
  AxisRecords records;
  AxisIdentification id;
  Eigen::VectorXd whole_prediction;  // the model simulated over the whole axis record
  double whole_fit_pct = 0.0;        // its fit [%] (estimation + validation data)
};

struct SysidResult {
  SysidConfig config;
  std::vector<AxisResult> axes;
  std::string source;                // what was flown (scenario, vehicle), for model.yaml
  std::string gains_json;            // the low-level gains used, as a JSON object (may be empty)
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
};

// Identifies every axis of the records (estimation / validation as cut by ExtractAxis).
AxisResult IdentifyRecords(const AxisRecords& records, const IdentifyOptions& options);

// Per-coefficient relative error [%] of an identified model against the thesis' (eq. 3.13 for x,
// 3.14 for y): {b, a1, a0}.
std::vector<double> ThesisErrorsPct(const AxisModel& identified, int axis);

// The model file: identified axes in the thesis form; an axis that was not identified (or has
// no second-order all-pole form) keeps the thesis model, and `source` says so.
PlantModel ToPlantModel(const SysidResult& result);

std::string SysidJson(const SysidResult& result);

// True if `gnuplot` is on the PATH.
bool GnuplotAvailable();

// Writes DIR/model.yaml, DIR/sysid.json, and with `plot` DIR/sysid_<axis>.{dat,gp,png}.
// Throws std::runtime_error if a file cannot be written or gnuplot is missing / fails.
void WriteSysidOutputs(const SysidResult& result, const std::string& dir, bool plot);

}  // namespace tacsim::sysid

#endif  // TACSIM_SRC_SYSID_REPORT_H_
