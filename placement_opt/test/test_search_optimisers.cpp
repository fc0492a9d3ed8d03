// Tests of the simulated annealing, genetic algorithm, tabu search and CMA-ES
// optimisers on the analytic objective.
#include <gtest/gtest.h>
