#pragma once
// Internal: CSV columns of each swarm message (names carry the unit suffix documented in
// docs/recording.md). Every row starts with the recording columns
//   reception_ns, source_ns, writer_guid, writer_seq.

#include <cstdio>
#include <string>

#include "swarm/mw/messages.hpp"

namespace swarm::recorder::detail {

inline void csv_double(std::string& s, double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    s += buf;
}
template <class I>
void csv_int(std::string& s, I v) {
    s += std::to_string(v);
}
inline void csv_vec(std::string& s, const msg::Vec3& v) {
    for (int i = 0; i < 3; ++i) {
        if (i) s += ',';
        csv_double(s, v[static_cast<std::size_t>(i)]);
    }
}

inline const char* csv_header(const msg::AgentState*) {
    return "id,seq,step,t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,"
           "p_radps,q_radps,r_radps,phase,neighbours";
}
inline void csv_fields(std::string& s, const msg::AgentState& m) {
    csv_int(s, m.id);
    s += ',';
    csv_int(s, m.seq);
    s += ',';
    csv_int(s, m.step);
    s += ',';
    csv_double(s, m.t);
    s += ',';
    csv_vec(s, m.position);
    s += ',';
    csv_vec(s, m.velocity);
    s += ',';
    csv_vec(s, m.euler);
    s += ',';
    csv_vec(s, m.body_rates);
    s += ',';
    csv_int(s, m.phase);
    s += ',';
    csv_int(s, m.neighbours);
}

inline const char* csv_header(const msg::FormationCommand*) {
    return "seq,phase,t_effective_s,mu,r_m,c_r_m2ps,l_r_m,c_h_mps,c_e_m2ps,l_e_m2,k_a,k_b,k_c,"
           "u_x_mps";
}
inline void csv_fields(std::string& s, const msg::FormationCommand& m) {
    csv_int(s, m.seq);
    s += ',';
    csv_int(s, m.phase);
    s += ',';
    for (double v : {m.t_effective, m.mu, m.r, m.c_r, m.l_r, m.c_h, m.c_e, m.l_e}) {
        csv_double(s, v);
        s += ',';
    }
    csv_vec(s, m.k);
    s += ',';
    csv_double(s, m.u_x);
}

inline const char* csv_header(const msg::RunControl*) {
    return "run_id,epoch_ns,duration_s,state,time_mode";
}
inline void csv_fields(std::string& s, const msg::RunControl& m) {
    csv_int(s, m.run_id);
    s += ',';
    csv_int(s, m.epoch_ns);
    s += ',';
    csv_double(s, m.duration);
    s += ',';
    csv_int(s, unsigned{m.state});
    s += ',';
    csv_int(s, unsigned{m.time_mode});
}

/// members: agent ids separated by spaces in one column.
inline const char* csv_header(const msg::ClockGrant*) {
    return "step,t_s,run_id,command_seq,members";
}
inline void csv_fields(std::string& s, const msg::ClockGrant& m) {
    csv_int(s, m.step);
    s += ',';
    csv_double(s, m.t);
    s += ',';
    csv_int(s, m.run_id);
    s += ',';
    csv_int(s, m.command_seq);
    s += ',';
    for (std::size_t i = 0; i < m.members.size(); ++i) {
        if (i) s += ' ';
        csv_int(s, m.members[i]);
    }
}

inline const char* csv_header(const msg::LinkStats*) {
    return "receiver,sender,t_s,offered,dropped,delayed,used,rejected";
}
inline void csv_fields(std::string& s, const msg::LinkStats& m) {
    csv_int(s, m.receiver);
    s += ',';
    csv_int(s, m.sender);
    s += ',';
    csv_double(s, m.t);
    s += ',';
    csv_int(s, m.offered);
    s += ',';
    csv_int(s, m.dropped);
    s += ',';
    csv_int(s, m.delayed);
    s += ',';
    csv_int(s, m.used);
    s += ',';
    csv_int(s, m.rejected);
}

}  // namespace swarm::recorder::detail
