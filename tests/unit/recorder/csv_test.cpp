// CSV export from the message descriptions: the columns and the cell format are the documented
// ones (docs/recording.md), the same as the hand-written export they replaced.
#include "csv.hpp"

#include <gtest/gtest.h>

#include "typed.hpp"

namespace swarm::recorder::detail {
namespace {

TEST(Csv, HeadersAreTheDocumentedColumns) {
    EXPECT_EQ(csv_header<msg::AgentState>(),
              "id,seq,step,t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_rad,pitch_rad,yaw_rad,"
              "p_radps,q_radps,r_radps,phase,neighbours");
    EXPECT_EQ(csv_header<msg::FormationCommand>(),
              "seq,phase,t_effective_s,mu,r_m,c_r_m2ps,l_r_m,c_h_mps,c_e_m2ps,l_e_m2,k_a,k_b,k_c,"
              "u_x_mps");
    EXPECT_EQ(csv_header<msg::RunControl>(), "run_id,epoch_ns,duration_s,state,time_mode");
    EXPECT_EQ(csv_header<msg::ClockGrant>(), "step,t_s,run_id,command_seq,members");
    EXPECT_EQ(csv_header<msg::LinkStats>(),
              "receiver,sender,t_s,offered,dropped,delayed,used,rejected");
}

TEST(Csv, RowsHaveOneCellPerColumnAndFullPrecision) {
    msg::AgentState s{7, 8, 9, 0.1, {1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}, 2, 5};
    std::string row;
    csv_fields(row, s);
    EXPECT_EQ(row, "7,8,9,0.10000000000000001,1,2,3,4,5,6,7,8,9,10,11,12,2,5");

    msg::RunControl r{3, -4, 12.5, 1, 1};
    row.clear();
    csv_fields(row, r);
    EXPECT_EQ(row, "3,-4,12.5,1,1");  // octets as numbers

    msg::ClockGrant g{10, 0.2, 3, 4, {1, 2, 30}};
    row.clear();
    csv_fields(row, g);
    EXPECT_EQ(row, "10,0.20000000000000001,3,4,1 2 30");  // members in one cell
}

TEST(Typed, EveryMessageHasAKindFoundByTopicAndType) {
    mw::Messages::for_each([](auto tag) {
        using T = typename decltype(tag)::type;
        const auto by_topic = kind_of_topic(mw::Description<T>::kTopic);
        const auto by_type = kind_of_type(mw::Description<T>::kType);
        ASSERT_TRUE(by_topic.has_value());
        ASSERT_TRUE(by_type.has_value());
        EXPECT_EQ(*by_topic, *by_type);
        EXPECT_EQ(default_topic(*by_topic), mw::Description<T>::kTopic);
        EXPECT_EQ(default_qos(*by_topic), mw::Description<T>::kQos);
    });
    EXPECT_EQ(record_qos(*kind_of_topic("swarm_state")), "state_record");
    EXPECT_EQ(record_qos(*kind_of_topic("swarm_command")), "command");
    EXPECT_FALSE(kind_of_topic("no_such_topic").has_value());
    msg::AgentState s;
    s.seq = 42;
    EXPECT_EQ(app_sequence(s), 42u);
    EXPECT_FALSE(app_sequence(msg::ClockGrant{}).has_value());
}

}  // namespace
}  // namespace swarm::recorder::detail
