// The model's own velocity field (guidance::velocity_field, Eq. 18 corrected) and its Jacobian by
// central finite differences at given positions, for the delay theory's check (issue 19:
// scripts/ring_delay_theory.py --check). Reads {"params": {mu, r, c_r, l_r, c_h, c_e, l_e, k,
// u_x}, "positions": [[x, y, z], ...]} (formation frame, origin 0, m) on stdin; writes
// {"field": F_i - u_c [m/s] per agent, "jacobian": dF_i/dx_j (3N x 3N, row 3i+a, column 3j+b)
// [1/s]}, every agent's neighbours being all the others at their current positions.
#include <Eigen/Core>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "swarm/guidance/params.hpp"
#include "swarm/guidance/potential.hpp"

namespace {

using swarm::guidance::PhaseParams;

std::vector<Eigen::Vector3d> fields(const std::vector<Eigen::Vector3d>& x, const PhaseParams& p) {
    std::vector<Eigen::Vector3d> out;
    const Eigen::Vector3d uc(p.u_x, 0.0, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
        std::vector<Eigen::Vector3d> nb;
        for (std::size_t j = 0; j < x.size(); ++j) {
            if (j != i) nb.push_back(x[j]);
        }
        out.push_back(swarm::guidance::velocity_field(x[i], Eigen::Vector3d::Zero(), nb, p) - uc);
    }
    return out;
}

}  // namespace

int main() {
    try {
        const auto in = nlohmann::json::parse(std::cin);
        const auto& q = in.at("params");
        PhaseParams p;
        p.mu = q.at("mu");
        p.r = q.at("r");
        p.c_r = q.at("c_r");
        p.l_r = q.at("l_r");
        p.c_h = q.at("c_h");
        p.c_e = q.at("c_e");
        p.l_e = q.at("l_e");
        p.k = Eigen::Vector3d(q.at("k")[0], q.at("k")[1], q.at("k")[2]);
        p.u_x = q.at("u_x");
        std::vector<Eigen::Vector3d> x;
        for (const auto& v : in.at("positions")) x.emplace_back(v[0], v[1], v[2]);
        const std::size_t n = x.size();
        constexpr double h = 1e-6;
        std::vector<std::vector<double>> jac(3 * n, std::vector<double>(3 * n, 0.0));
        for (std::size_t j = 0; j < n; ++j) {
            for (int b = 0; b < 3; ++b) {
                auto plus = x, minus = x;
                plus[j][b] += h;
                minus[j][b] -= h;
                const auto fp = fields(plus, p), fm = fields(minus, p);
                for (std::size_t i = 0; i < n; ++i) {
                    for (int a = 0; a < 3; ++a) {
                        jac[3 * i + a][3 * j + b] = (fp[i][a] - fm[i][a]) / (2 * h);
                    }
                }
            }
        }
        nlohmann::json f = nlohmann::json::array();
        for (const auto& v : fields(x, p)) f.push_back({v[0], v[1], v[2]});
        std::cout << nlohmann::json{{"field", f}, {"jacobian", jac}}.dump() << '\n';
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "ring_jacobian_probe: " << e.what() << '\n';
        return 2;
    }
}
