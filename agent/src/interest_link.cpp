#include "interest_link.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>

#include "swarm/sim/engine.hpp"

namespace swarm::agent {

namespace {
// A re-subscription keeps the previous reader this long: longer than a new reader takes to be
// matched by the writers (3-42 ms measured on loopback, both vendors and mixed), shorter than a
// beacon period, so at most two readers exist at a time.
constexpr auto kGrace = std::chrono::milliseconds(400);
// The partition list of a reader that wants nobody's states (an empty list is the default
// partition, which the supervisor's writers use).
constexpr const char* kNobody = "agent/none";
}  // namespace

std::uint64_t Traffic::received_total() const noexcept {
    std::uint64_t n = 0;
    for (auto r : received) n += r;
    return n;
}

InterestLink::InterestLink(const sim::Scenario& scenario, std::uint32_t self,
                           mw::Participant& participant, std::string_view beacon_qos,
                           OpenStateReader open_state_reader, bool secured)
    : self_(self),
      n_(static_cast<std::uint32_t>(std::max(0, scenario.agents.count))),
      secured_(secured),
      open_(std::move(open_state_reader)),
      last_seq_(n_, 0),
      beacon_seen_(n_, false) {
    traffic_.received.assign(n_, 0);
    traffic_.first_state_t.assign(n_, std::numeric_limits<double>::quiet_NaN());
    if (!scenario.network.interest.enabled) {
        reader_ = open_(secured_ ? mw::kAllPartitions : std::vector<std::string>{});
        return;
    }
    tracker_.emplace(self, n_, interest_rule(scenario));
    std::vector<Eigen::Vector3d> x0;
    for (const auto& v : sim::initial_states(scenario)) x0.push_back(v.position);
    tracker_->initial(x0);
    (void)tracker_->update(0);
    beacon_out_ = participant.writer<msg::Beacon>(
        std::string(mw::kBeaconTopic), beacon_qos,
        secured_ ? std::vector<std::string>{mw::agent_partition(self)}
                 : std::vector<std::string>{});
    beacon_in_ =
        participant.reader<msg::Beacon>(std::string(mw::kBeaconTopic), beacon_qos,
                                        secured_ ? mw::kAllPartitions : std::vector<std::string>{});
    subscribed_ = tracker_->ids();
    reader_ = open_(partitions(subscribed_));
}

std::vector<std::string> InterestLink::partitions(const std::vector<std::uint32_t>& ids) {
    std::vector<std::string> p;
    for (std::uint32_t j : ids) p.push_back(mw::agent_partition(j));
    if (p.empty()) p.emplace_back(kNobody);
    return p;
}

void InterestLink::count(const mw::Received<msg::AgentState>& r, double now) {
    if (r.data.id >= n_ || r.data.id == self_) return;
    if (traffic_.received[r.data.id]++ == 0) traffic_.first_state_t[r.data.id] = now;
}

void InterestLink::take_states(std::vector<mw::Received<msg::AgentState>>& out, double now) {
    if (previous_) {
        // Old reader first, then the new one; a sample both delivered is taken once.
        const std::size_t from = out.size();
        previous_->take(out);
        reader_->take(out);
        if (secured_) traffic_.forged += mw::drop_forged(out, from);
        std::size_t w = from;
        for (std::size_t i = from; i < out.size(); ++i) {
            const auto& d = out[i].data;
            if (d.id < n_ && d.seq != 0 && d.seq <= last_seq_[d.id]) {
                ++traffic_.duplicates;
                continue;
            }
            if (d.id < n_) last_seq_[d.id] = d.seq;
            count(out[i], now);
            if (w != i) out[w] = std::move(out[i]);
            ++w;
        }
        out.resize(w);
        return;
    }
    const std::size_t from = out.size();
    reader_->take(out);
    if (secured_) traffic_.forged += mw::drop_forged(out, from);
    for (std::size_t i = from; i < out.size(); ++i) {
        const auto& d = out[i].data;
        if (d.id < n_) last_seq_[d.id] = std::max(last_seq_[d.id], d.seq);
        count(out[i], now);
    }
}

std::uint32_t InterestLink::take_beacons() {
    if (!beacon_in_) return 0;
    beacons_.clear();
    beacon_in_->take(beacons_);
    if (secured_) traffic_.forged += mw::drop_forged(beacons_);
    for (const auto& b : beacons_) {
        const auto& m = b.data;
        if (m.id == self_ || m.id >= n_ || m.step > static_cast<std::uint64_t>(INT64_MAX)) {
            continue;
        }
        ++traffic_.beacons;
        if (!tracker_->beacon(m.id, static_cast<std::int64_t>(m.step),
                              {m.position[0], m.position[1], m.position[2]})) {
            continue;  // non-finite: never enters the rule
        }
        if (!beacon_seen_[m.id]) {
            beacon_seen_[m.id] = true;
            ++beacon_seen_count_;
        }
    }
    return beacon_seen_count_;
}

bool InterestLink::update(std::int64_t k, AgentCore& core, bool defer) {
    if (!tracker_) return false;
    const bool changed = tracker_->update(k);
    if (changed) core.retain_only(tracker_->ids());
    const auto& t = tracker_->rule().timing;
    const std::int64_t next = t.beacon_step_for(k) + t.beacon_period;
    std::vector<std::uint32_t> want = tracker_->ids();
    if (k >= next + t.discovery_delay / 2) {
        const auto ahead = tracker_->preview(next);
        std::vector<std::uint32_t> both;
        std::set_union(want.begin(), want.end(), ahead.begin(), ahead.end(),
                       std::back_inserter(both));
        want = std::move(both);
    }
    // Re-subscribe to add a peer; to drop the ones that left only once they are a quarter of
    // what is wanted (each re-subscription is a new reader that every participant discovers:
    // at 100 agents, dropping at every change was a discovery storm).
    const bool adds =
        !std::includes(subscribed_.begin(), subscribed_.end(), want.begin(), want.end());
    const std::size_t extra =
        subscribed_.size() > want.size() ? subscribed_.size() - want.size() : 0;
    if (adds || (changed && extra >= std::max<std::size_t>(2, want.size() / 4))) {
        if (defer) {
            pending_ = std::move(want);
        } else {
            resubscribe(want);
        }
    }
    return changed;
}

void InterestLink::housekeeping() {
    if (previous_ && std::chrono::steady_clock::now() >= previous_until_) {
        std::vector<mw::Received<msg::AgentState>> drained;  // taken by now, or unwanted
        previous_->take(drained);
        previous_.reset();
    }
    if (!pending_) return;
    auto ids = std::move(*pending_);
    pending_.reset();
    if (ids != subscribed_) resubscribe(ids);
}

bool InterestLink::ready_for(std::int64_t k, std::span<const std::uint32_t> members) const {
    return !tracker_ || tracker_->complete(tracker_->rule().timing.beacon_step_for(k), members);
}

void InterestLink::on_beacon(std::function<void()> fn) {
    if (beacon_in_) beacon_in_->on_data(std::move(fn));
}

void InterestLink::resubscribe(const std::vector<std::uint32_t>& ids) {
    // Make before break: the new reader exists before the old one goes.
    auto fresh = open_(partitions(ids));
    subscribed_ = ids;
    if (on_data_) fresh->on_data(on_data_);
    if (previous_) {
        std::vector<mw::Received<msg::AgentState>> drained;  // states of peers that left
        previous_->take(drained);
    }
    previous_ = std::move(reader_);
    reader_ = std::move(fresh);
    previous_until_ = std::chrono::steady_clock::now() + kGrace;
    ++resubscriptions_;
}

void InterestLink::publish_beacon(const PeerState& s) {
    if (!tracker_) return;
    const auto k = static_cast<std::int64_t>(s.step);
    if (k % tracker_->rule().timing.beacon_period != 0) return;
    // Once per step: the start announcements repeat x_0, the beacon (reliable, kept for late
    // joiners) need not.
    if (k <= last_beacon_step_) return;
    last_beacon_step_ = k;
    (void)tracker_->beacon(self_, k, s.position);
    msg::Beacon m;
    m.id = self_;
    m.step = s.step;
    m.t = s.t;
    m.position = {s.position.x(), s.position.y(), s.position.z()};
    m.velocity = {s.velocity.x(), s.velocity.y(), s.velocity.z()};
    (void)beacon_out_->write(m);
}

std::uint32_t InterestLink::start_seen() const noexcept {
    if (!tracker_) return 0;
    for (std::uint32_t j : tracker_->ids()) {
        if (traffic_.received[j] == 0) return std::min(beacon_seen_count_, n_ >= 2 ? n_ - 2 : 0);
    }
    return beacon_seen_count_;
}

void InterestLink::on_data(std::function<void()> fn) {
    on_data_ = std::move(fn);
    reader_->on_data(on_data_);
}

void InterestLink::note_neighbours(std::span<const std::uint32_t> ids) {
    // Both ascending: count the symmetric difference.
    std::size_t i = 0, j = 0;
    while (i < used_.size() || j < ids.size()) {
        if (j == ids.size() || (i < used_.size() && used_[i] < ids[j])) {
            ++traffic_.neighbour_set_changes;
            ++i;
        } else if (i == used_.size() || ids[j] < used_[i]) {
            ++traffic_.neighbour_set_changes;
            ++j;
        } else {
            ++i;
            ++j;
        }
    }
    used_.assign(ids.begin(), ids.end());
    traffic_.wanted_peer_steps += tracker_ ? tracker_->ids().size() : (n_ > 0 ? n_ - 1 : 0);
}

nlohmann::json InterestLink::json(double t, std::uint64_t used) const {
    const double per_s = t > 0.0 ? 1.0 / t : 0.0;
    nlohmann::json first = nlohmann::json::array();
    for (double x : traffic_.first_state_t) {
        first.push_back(std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x));
    }
    nlohmann::json j{
        {"t", t},
        {"states_received", traffic_.received_total()},
        {"states_received_per_s", static_cast<double>(traffic_.received_total()) * per_s},
        {"states_used", used},
        {"states_used_per_s", static_cast<double>(used) * per_s},
        {"duplicates", traffic_.duplicates},
        {"forged_dropped", traffic_.forged},
        {"wanted_peer_steps", traffic_.wanted_peer_steps},
        {"beacons_received", traffic_.beacons},
        {"neighbour_set_changes", traffic_.neighbour_set_changes},
        {"neighbour_set_changes_per_s",
         static_cast<double>(traffic_.neighbour_set_changes) * per_s},
        {"received_from", traffic_.received},
        {"first_state_t", first},
    };
    nlohmann::json im{{"enabled", enabled()}};
    if (tracker_) {
        const auto& r = tracker_->rule();
        im["set"] = tracker_->ids();
        im["set_changes"] = tracker_->changes();
        im["resubscriptions"] = resubscriptions_;
        im["margin"] = r.timing.margin;
        im["enter_radius"] = r.enter_radius;
        im["leave_radius"] = r.leave_radius;
        im["beacon_period_steps"] = r.timing.beacon_period;
        im["discovery_delay_steps"] = r.timing.discovery_delay;
    }
    j["interest"] = im;
    return j;
}

}  // namespace swarm::agent
