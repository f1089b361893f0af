#pragma once
// The paper's parameter tables as PhaseParams, shared by the guidance unit tests.
#include <Eigen/Core>

#include "swarm/guidance/params.hpp"

namespace swarm::guidance::testing {

/// Table 1 (Section III): C_r 10, L_r 1, C_h 1, C_e 1.5, L_e 1.5, u_x 1.
inline PhaseParams table1(double mu, double r, const Eigen::Vector3d& k) {
    PhaseParams p;
    p.mu = mu;
    p.r = r;
    p.c_r = 10.0;
    p.l_r = 1.0;
    p.c_h = 1.0;
    p.c_e = 1.5;
    p.l_e = 1.5;
    p.k = k;
    p.u_x = 1.0;
    return p;
}

/// Table 2 (Section IV): r 8, C_r 10, L_r 1.8, C_h 1, C_e 5, L_e 9, u_x 11.3.
inline PhaseParams table2(double mu, const Eigen::Vector3d& k) {
    PhaseParams p;
    p.mu = mu;
    p.r = 8.0;
    p.c_r = 10.0;
    p.l_r = 1.8;
    p.c_h = 1.0;
    p.c_e = 5.0;
    p.l_e = 9.0;
    p.k = k;
    p.u_x = 11.3;
    return p;
}

}  // namespace swarm::guidance::testing
