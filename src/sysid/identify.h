// One axis of the identification (thesis sec. 3.2.1): ARX fit on estimation records, inverse-ZOH
// conversion to continuous time, reduction to the thesis form b / (s^2 + a1 s + a0) (or an
// output-error refinement of it), figures (poles, natural frequency, damping, DC gain) and the
// fit of the simulated model response on held-out validation data.
#ifndef TACSIM_SRC_SYSID_IDENTIFY_H_
#define TACSIM_SRC_SYSID_IDENTIFY_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/vehicle/plant_model.h"
#include "src/sysid/arx.h"
#include "src/sysid/lti.h"

namespace tacsim::sysid {

enum class FitMethod {
  // Thesis: ARX least squares, inverse ZOH, numerator s-term dropped (poles and DC gain kept).
  kArx,
  // ARX as the initial guess, then an output-error fit of b / den(s) (src/sysid/output_error.h):
  // unbiased under measurement noise, where ARX is not.
  kOutputError,
};

struct IdentifyOptions {
  ArxOrder order;                    // thesis: na = 2, nb = 2, nk = 1
  FitMethod method = FitMethod::kArx;
  double min_fit_pct = 90.0;         // below this the fit is reported as poor [%]
};

struct AxisIdentification {
  // Stage 1, always: the discrete least-squares ARX model, its inverse-ZOH continuous form (num
  // with n+1 coefficients, e.g. c1 s + c0 for n = 2; den monic) and its validation fit.
  ArxFit arx;
  bool arx_continuous_ok = false;       // false if d2c failed (e.g. a pole on the negative axis)
  std::string arx_continuous_error;     // why, if it failed
  TransferFunction arx_continuous;
  double arx_fit_pct = 0.0;             // simulated ARX model on the validation record [%]
  Eigen::VectorXd arx_prediction;

  // The reported model: all-pole b / den(s) (the thesis form for order 2) if available, else
  // the full ARX continuous model. den monic; for kArx, num = [c0] (c1 dropped) and den as ARX.
  TransferFunction model;
  bool all_pole = false;                // model is b / den(s) (num has one coefficient)
  bool has_thesis_form = false;         // all_pole and second order
  AxisModel thesis_form;                // b, a1, a0 (valid if has_thesis_form)
  double numerator_s_term_s = 0.0;      // c1 / c0 of the ARX continuous numerator [s]
  std::vector<PoleFigures> poles;       // of `model`, by increasing natural frequency
  double wn_radps = 0.0;                // second order: sqrt(a0) [rad/s]
  double zeta = 0.0;                    // second order: a1 / (2 sqrt(a0)) [-]
  double dc_gain = 0.0;                 // steady-state gain of `model` [-]
  int oe_iterations = 0;                // kOutputError: Levenberg-Marquardt iterations
  // MATLAB compare's NRMSE fit [%] of `model`'s simulated response on the validation record,
  // over the samples after the first Lag() (which are the initial conditions).
  double fit_pct = 0.0;
  bool poor_fit = false;                // fit_pct < options.min_fit_pct
  Eigen::VectorXd prediction;           // response behind fit_pct
};

// Throws InputError on unusable data (too short, not exciting; for kArx also a pole without
// continuous equivalent).
AxisIdentification IdentifyAxis(const std::vector<IoData>& estimation, const IoData& validation,
                                const IdentifyOptions& options);

// The discrete ARX(n, n, 1) model that is the exact ZOH equivalent of b/(s^2 + a1 s + a0) at ts_s.
ArxModel DiscretizeAxisModel(const AxisModel& model, double ts_s);

}  // namespace tacsim::sysid

#endif  // TACSIM_SRC_SYSID_IDENTIFY_H_
