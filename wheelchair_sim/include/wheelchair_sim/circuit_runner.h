#pragma once

#include "wheelchair_hw/scan.h"
#include "wheelchair_hw/velocity_command.h"
#include "wheelchair_sim/circuit.h"
#include "wheelchair_sim/simulation.h"

namespace wheelchair_sim {

// Drives a simulation round a circuit, tick by tick, until the circuit
// finishes or its time limit passes, telling a listener what happened.
class CircuitRunner {
 public:
  class Listener {
   public:
    virtual ~Listener() = default;
    // After each tick: the command given and the simulation's new state.
    virtual void onTick(const Simulation&, const wheelchair_hw::VelocityCommand&) {}
    virtual void onScan(const Simulation&, const wheelchair_hw::Scan&) {}
  };

  struct Result {
    double sim_s = 0.0;
    double wall_s = 0.0;
    uint64_t ticks = 0;
    uint64_t scans = 0;
    int collisions = 0;
    bool finished = false;  // false: stopped by the time limit
  };

  static Result run(Simulation& simulation, Circuit& circuit, Listener* listener = nullptr);
};

}  // namespace wheelchair_sim
