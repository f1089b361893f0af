// Test tool: turns a `swarm sim` trajectory.csv into a recording, as if every agent had
// published its state at each output frame (one writer per agent, XCDR1 payloads from
// mw/codec.hpp, reception time = a fixed epoch + sim time), with the scenario and seed in the
// metadata. `swarm analyze` of that file must reproduce `swarm sim`'s summary.
//
//   recorder_trajectory_to_recording TRAJECTORY.csv SCENARIO.yaml OUT.swrec SEED
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "swarm/mw/codec.hpp"
#include "swarm/recorder/storage.hpp"
#include "swarm/sim/output.hpp"

int main(int argc, char** argv) {
    using namespace swarm;
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s TRAJECTORY.csv SCENARIO.yaml OUT.swrec SEED\n", argv[0]);
        return 2;
    }
    try {
        const auto frames = sim::read_trajectory_csv(argv[1]);
        std::ifstream in(argv[2], std::ios::binary);
        std::ostringstream scenario;
        scenario << in.rdbuf();
        auto w = recorder::open_writer(argv[3]);
        w->set_metadata(recorder::meta::kScenario, scenario.str());
        w->set_metadata(recorder::meta::kScenarioPath, argv[2]);
        w->set_metadata(recorder::meta::kSeed, argv[4]);
        w->set_metadata(recorder::meta::kVendor, "synthetic");
        constexpr std::int64_t kEpoch = 1'800'000'000'000'000'000;
        std::map<std::uint32_t, std::uint64_t> seq;
        std::vector<recorder::SerializedMessage> batch;
        for (std::size_t k = 0; k < frames.size(); ++k) {
            const auto& f = frames[k];
            for (std::size_t i = 0; i < f.ids.size(); ++i) {
                msg::AgentState s;
                s.id = f.ids[i];
                s.seq = ++seq[s.id];
                s.step = k;
                s.t = f.t;
                s.position = {f.position[i].x(), f.position[i].y(), f.position[i].z()};
                s.velocity = {f.velocity[i].x(), f.velocity[i].y(), f.velocity[i].z()};
                recorder::SerializedMessage m;
                m.topic = "swarm_state";
                m.type = std::string(mw::codec::kStateType);
                m.payload = mw::codec::encode(s);
                m.writer_guid[0] = 0x42;
                m.writer_guid[15] = static_cast<std::uint8_t>(s.id);
                m.writer_guid[14] = static_cast<std::uint8_t>(s.id >> 8);
                m.writer_seq = s.seq;
                m.reception_timestamp_ns = kEpoch + std::llround(f.t * 1e9) + 1000 * s.id;
                m.source_timestamp_ns = m.reception_timestamp_ns - 200'000;
                batch.push_back(std::move(m));
            }
        }
        w->write(batch);
        w->close();
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "trajectory_to_recording: %s\n", e.what());
        return 1;
    }
}
