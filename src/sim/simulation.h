// The fixed-rate multi-clock runner. One physics clock (default 1 kHz) drives everything; the
// motion-capture model, the low-level PID cascade (default 200 Hz), the tactics (default 0.5 s),
// the logger and any observers (video) tick on integer divisions of it, so runs are deterministic.
//
// Per physics step k (t = k dt):
//   target mocap body <- scenario motion; each vehicle's true state -> mocap model
//   tactic tick (t >= take-off end): Observation (estimate, target if sensed, inbox) -> Step()
//   low-level tick: inner loop (if the tactic has one) -> setpoint; PID cascade -> motor commands
//   external wrenches (aero hook) -> xfrc_applied; mj_step; crash checks; log tick
// Per-vehicle parts of these run on a thread pool (the scenario's `threads`); see ForEachVehicle.
// Outputs do not depend on the thread count.
#ifndef TACSIM_SRC_SIM_SIMULATION_H_
#define TACSIM_SRC_SIM_SIMULATION_H_

#include <atomic>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "src/tactic/tactic.h"
#include "src/sim/metrics.h"
#include "src/yaml/yaml_reader.h"
#include "src/io/scenario.h"
#include "src/safety/safety_filter.h"
#include "src/sensing/comms.h"
#include "src/estimation/vehicle_sensing.h"
#include "src/sim/compose.h"
#include "src/sim/contact_gate.h"
#include "src/sim/log.h"
#include "src/sim/thread_pool.h"
#include "src/vehicle/binding.h"
#include "src/vehicle/qball_controller.h"

namespace tacsim {

// Per-vehicle runtime view (read-only for observers).
struct VehicleRuntime {
  std::string name;
  // Ids in the composed scene (model(), data()): what renders, and what MuJoCo's tools load.
  int body_id = -1;
  int qpos_adr = -1, qvel_adr = -1;
  int actuator_ids[4] = {-1, -1, -1, -1};
  int site_ids[4] = {-1, -1, -1, -1};
  int cage_geom = -1;
  // Where its physics runs (the scenario's physics_worlds): its own MuJoCo world, or the composed
  // scene shared with the team, in which case these are model() and data() and world_ids are
  // the ids above. Owned by the Simulation.
  mjModel* world_model = nullptr;
  mjData* world_data = nullptr;
  VehicleBinding world_ids;
  VehicleParams params;
  std::unique_ptr<QballController> controller;
  std::unique_ptr<VehicleSensing> mocap;  // mocap + IMU + onboard estimator
  std::unique_ptr<Tactic> tactic;
  std::vector<std::string> diag_names;
  std::vector<double> diagnostics;        // last tactic diagnostics (NaN before the first)
  TacticReport report;                    // last tactic report (empty before the first)
  RigidBodyState truth, estimate;
  PositionSetpoint setpoint;              // what the PID tracks now
  std::string mode = "takeoff";
  bool airborne = false, crashed = false, alive = true;
  double crash_time_s = -1.0;
  double start_z_m = 0.0;                 // COM height at t = 0 (take-off ramp start) [m]
  bool motor_failed[4] = {false, false, false, false};
  std::vector<FaultConfig> faults;        // pending, sorted by time
  long setpoint_rejections = 0;           // non-finite tactic outputs held
  // Safety layer (src/safety): nullptr filter = opted out or layer off.
  std::unique_ptr<SafetyFilter> safety;
  std::unique_ptr<NeighbourTable> known;  // newest predictions received from the others
  PositionSetpoint flown_setpoint;        // = setpoint unless the layer deflected it
  // The tactic's own predictions broadcast, oldest first, from the one the neighbours hold now
  // (sent comms.latency_s ago or earlier) on: the filter's own nominal (empty: the closed loop).
  std::deque<PredictedTrajectory> own_sent;
  bool deflected = false;                 // the layer changed the setpoint at the last tick
  double last_deflected_s = -1e9;         // when it last did [s]
  bool in_intervention = false;           // an intervention episode is open
  long safety_interventions = 0;
};

// External wrenches (world frame force/torque about each vehicle's COM), e.g. src/aero.
class WrenchSource {
 public:
  virtual ~WrenchSource() = default;
  // Adds to force/torque (one entry per vehicle, pre-zeroed by the runner). Each vehicle's
  // physics state is in its world_data, indexed by its world_ids.
  virtual void Apply(double t_s, double dt_s, const std::vector<VehicleRuntime>& vehicles,
                     std::vector<Eigen::Vector3d>* force_n, std::vector<Eigen::Vector3d>* torque_nm) = 0;
  // The runner's way to run f(i) for i in [0, n) on its thread pool (unset: serially). A source
  // may use it for per-vehicle work that writes only vehicle i's results.
  using ParallelFor = std::function<void(int n, const std::function<void(int)>& f)>;
  void SetParallel(ParallelFor parallel) { parallel_ = std::move(parallel); }

 protected:
  ParallelFor parallel_;
};

class Simulation;
// Called after every physics step (video recorders, custom probes). Must not modify the sim.
using StepObserver = std::function<void(const Simulation&)>;

struct EventRecord {
  double t_s;
  std::string vehicle, event, detail;
};

// Builds a tactic by registered name (controllers/registry.h's MakeTactic); injected so the core
// library does not depend on the plug-ins.
using TacticMaker = std::function<std::unique_ptr<Tactic>(const std::string& name,
                                                          const TacticContext& ctx, YamlMap& params)>;

class Simulation {
 public:
  // Composes the scene, builds controllers and tactics. Throws InputError on bad input.
  Simulation(const Scenario& scenario, const TacticMaker& make_tactic);
  ~Simulation();

  void AddLogSink(LogSink* sink) { sinks_.push_back(sink); }
  void AddObserver(StepObserver obs) { observers_.push_back(std::move(obs)); }
  void SetWrenchSource(std::unique_ptr<WrenchSource> src);
  // Receives every event (mode switches, packets, crashes, faults) as it happens.
  void SetEventSink(std::function<void(const EventRecord&)> sink) { event_sink_ = std::move(sink); }
  // Progress callback, called about once per simulated second.
  void SetProgress(std::function<void(double t_s, double duration_s)> p) { progress_ = std::move(p); }

  // Run() stops at the next physics step once *flag is non-zero (src/sim/interrupt.h), after a
  // final log row at that time; stopped_early() then says so.
  void SetStopFlag(const std::atomic<int>* flag) { stop_flag_ = flag; }
  bool stopped_early() const { return stopped_early_; }
  // Runs to the scenario's duration (or until `until_s` if smaller). Never throws from the loop.
  void Run(double until_s = -1.0);
  // One physics step.
  void Step();

  const Scenario& scenario() const { return scenario_; }
  const std::string& scene_xml() const { return scene_xml_; }
  // The composed scene (every vehicle, the world and the target). With per-vehicle worlds its
  // data is brought up to date from them (mj_forward) when asked for, so observers and renderers
  // see one scene either way.
  const mjModel* model() const { return model_.get(); }
  const mjData* data() const;
  // The scenario's physics_worlds: every vehicle steps in its own MuJoCo world (false, the
  // default), or the team shares the composed scene (true).
  bool shared_world() const { return scenario_.physics_worlds == Scenario::PhysicsWorlds::kShared; }
  double time_s() const { return step_ * dt_; }
  const std::vector<VehicleRuntime>& vehicles() const { return vehicles_; }
  Eigen::Vector3d target_position() const;  // the truth [m] (zero without a target)
  Eigen::Vector3d target_velocity() const;  // the truth [m/s]
  // What the metrics grade at a log tick: true states with the tactics' last reports, and the
  // true target (src/sim/metrics.h). Public so a test can grade a window of its own.
  std::vector<GradedVehicle> GradedVehicles() const;
  TargetTruth TrueTarget() const;
  bool has_target() const { return scenario_.target.motion != TargetConfig::Motion::kNone; }
  const MetricsAccumulator& metrics() const { return *metrics_; }
  MetricsAccumulator& mutable_metrics() { return *metrics_; }
  CommsStats comms_stats() const { return comms_->stats(); }
  double tactic_start_s() const { return scenario_.takeoff_s; }
  std::vector<LogColumn> LogColumns() const;
  // Threads running the per-vehicle work (the scenario's `threads`; 0 there: the number of cores).
  int threads() const { return pool_->size(); }

 private:
  void Build(const TacticMaker& make_tactic);
  void ReadTruth(VehicleRuntime& v);
  Observation MakeObservation(int i, bool with_inbox);
  void TacticTick();
  void ApplyCommand(int i, Command cmd);  // a tactic's output: setpoint, events, packets
  void LowLevelTick();
  void ApplyFaults();
  void Crash(int i, const std::string& why);  // once per vehicle: event, metrics, mode
  void Crash(int i, const std::string& why, double t_s);  // the same at time t_s
  // MuJoCo resets the whole mjData when any qpos/qvel/qacc is non-finite or beyond mjMAXVAL
  // (mj_checkPos/Vel/Acc). Step() saves the state before mj_step and, after such a reset,
  // restores it, takes the vehicle the bad value belongs to out of the arena (crashed,
  // "non-finite state") and redoes the step, so the others fly on.
  // One MuJoCo world and the vehicles stepping in it: the composed scene with the whole team, or
  // one vehicle's own world.
  struct World {
    MjModelPtr own_model;  // a vehicle's own world; the shared world is model_ / data_
    MjDataPtr own_data;
    mjModel* m = nullptr;
    mjData* d = nullptr;
    std::vector<int> members;  // its vehicles
    // SaveStepState(): what mj_step reads, as it was before the step.
    std::vector<mjtNum> saved_qpos, saved_qvel, saved_act, saved_warmstart, saved_ctrl, saved_xfrc,
        saved_qfrc, saved_mocap_pos, saved_mocap_quat;
    mjtNum saved_time = 0.0;
    // A vehicle's own world: contacts off for a step that cannot have one (src/sim/contact_gate.h).
    std::optional<ContactGate> gate;
  };
  void BuildWorlds();
  void StepWorld(World& w);  // save, mj_step, recover (below)
  void SaveStepState(World& w);
  bool RecoverFromMujocoReset(World& w);
  void TakeOutOfArena(VehicleRuntime& v);
  // Vehicle i after mj_step, at the new time t_s: parking, truth, the next mocap sample, crash
  // tests.
  void AfterPhysics(int i, double t_s);
  void CheckContacts();      // shared world: cage-to-cage contacts end both vehicles
  void CheckCageOverlaps();  // per-vehicle worlds: the same test, between the worlds
  void SyncView() const;     // the composed scene's data from the per-vehicle worlds
  void LogTick();
  void Event(const std::string& vehicle, const std::string& event, const std::string& detail);
  void Event(const std::string& vehicle, const std::string& event, const std::string& detail, double t_s);
  // f(i) for every vehicle on the pool (src/sim/thread_pool.h); f writes only vehicle i's state.
  // Events raised meanwhile are held per vehicle and then emitted in vehicle order, as a serial
  // loop would have emitted them.
  void ForEachVehicle(const std::function<void(int)>& f, bool parallel = true);
  void FlushEvents();
  // Safety layer (src/sim/simulation_safety.cc).
  void SafetyBuild();
  void SafetyCheckRings();  // infeasible rings: warnings (or an InputError with safety.strict)
  const PositionSetpoint& SafeSetpoint(int i, bool tactic_phase);
  void SafetyTick();
  // What vehicle i broadcasts at t while its motors run (src/safety/README.md, Radio).
  // Keeps a tactic's plan in own_sent (called for vehicle i alone, on the pool).
  PredictedTrajectory OwnPrediction(int i, double t);
  // The tactic's own prediction at t (Tactic::PredictedPath) as broadcast; empty if none.
  PredictedTrajectory TacticPlan(int i, double t) const;

  Scenario scenario_;
  std::string scene_xml_;
  MjModelPtr model_;
  mutable MjDataPtr data_;
  double dt_ = 0.001;
  long step_ = 0;
  long steps_per_low_level_ = 5, steps_per_tactic_ = 500, steps_per_log_ = 50;
  int target_mocap_id_ = -1;
  std::vector<VehicleRuntime> vehicles_;
  std::unique_ptr<CommsChannel> comms_;
  std::unique_ptr<WrenchSource> wrench_source_;
  std::unique_ptr<MetricsAccumulator> metrics_;
  std::vector<LogSink*> sinks_;
  std::vector<StepObserver> observers_;
  std::function<void(const EventRecord&)> event_sink_;
  std::function<void(double, double)> progress_;
  std::vector<Eigen::Vector3d> force_, torque_;
  bool header_written_ = false;
  const std::atomic<int>* stop_flag_ = nullptr;
  bool stopped_early_ = false;
  std::unique_ptr<CommsChannel> safety_comms_;  // same radio model, its own loss stream
  StaticObstacles obstacles_;
  long steps_per_broadcast_ = 100;
  long safety_interventions_ = 0;
  std::vector<std::string> safety_names_;
  std::vector<char> safety_gone_;  // crashed or removed: forgotten by every table
  std::vector<std::pair<std::string, std::string>> safety_warnings_;  // SafetyBuild's (vehicle, detail), sent at t = 0
  std::vector<World> worlds_;      // one (shared) or one per vehicle
  // Per-vehicle worlds: the composed scene's data is made on first use and brought up to date
  // when it is asked for after a step (SyncView); index maps from each vehicle's world into it.
  struct ViewMap {
    std::vector<std::pair<int, int>> qpos, qvel, ctrl, act, body;  // (world index, scene index)
  };
  std::vector<ViewMap> view_maps_;
  mutable bool view_stale_ = false;
  std::unique_ptr<ThreadPool> pool_;
  bool deferring_ = false;                        // events go to deferred_ (parallel phases)
  std::vector<std::vector<EventRecord>> deferred_;  // per vehicle, twice (Step)
  std::vector<int> cage_owner_;                   // geom id -> vehicle whose cage it is, or -1
  double cos_crash_tilt_ = -1.0;                  // below it the tilt test is evaluated exactly
  bool parallel_team_ = false;                    // team large enough to share its work on the pool
  std::vector<Eigen::Vector3d> positions_;        // TacticTick scratch: true positions
  std::vector<bool> flying_;                      // TacticTick scratch: alive and not crashed
  std::vector<Observation> observations_;         // TacticTick scratch (parallel path)
  std::vector<Command> commands_;
  std::vector<PredictedTrajectory> predictions_;  // SafetyTick scratch: what each broadcasts
  struct Cage {                                   // CheckCageOverlaps scratch
    const mjtNum* pos;
    mjtNum r, margin, lo, hi;                     // radius, margin, x interval
    int contype, conaffinity, vehicle;
  };
  std::vector<Cage> cages_;
  std::vector<std::pair<int, int>> cage_pairs_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_SIMULATION_H_
