# A sweep with a transport-loss axis (issue 19): realtime runs over DDS, each in a network
# namespace whose loopback drops the given fraction of UDP datagrams, for both vendors.
# 4 point masses, 6 s of phase A (the formation itself is not what is tested: the transport is).
# Not 0.6: at 60 % UDP loss the realtime run's end fails (an agent misses the supervisor's
# reliable stop for 10 s; docs/study.md).
name: transport
scenario: ../../../scenarios/paper_table2_pointmass.yaml
seeds: [1]
set:
  agents.count: 4
  time.duration: 6
  phases[1].t_start: 6
  phases[2].t_start: 7
axes:
  - {name: vendor, field: vendor, values: [cyclonedds, fastdds]}
  - {name: transport_loss, field: network.transport_loss, values: [0, 0.1, 0.3]}
