#include "wheelchair_sim/circuit_runner.h"

#include <chrono>

namespace wheelchair_sim {

CircuitRunner::Result CircuitRunner::run(Simulation& sim, Circuit& circuit, Listener* listener) {
  const auto wall_start = std::chrono::steady_clock::now();
  const double limit = circuit.timeLimit();
  Result result;
  while (!circuit.finished() && sim.time() < limit) {
    const wheelchair_hw::VelocityCommand command = circuit.command(sim.time(), sim.groundTruth());
    sim.step(command);
    if (listener) {
      for (const wheelchair_hw::Scan& scan : sim.scans()) listener->onScan(sim, scan);
      listener->onTick(sim, command);
    }
  }
  result.finished = circuit.finished();
  result.sim_s = sim.time();
  result.ticks = sim.ticks();
  result.scans = sim.scansProduced();
  result.collisions = sim.collisions();
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace wheelchair_sim
