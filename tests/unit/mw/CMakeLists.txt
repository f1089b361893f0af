swarm_unit_test(mw_codec_test SOURCES codec_test.cpp LIBS swarm::codec)
if(SWARM_WITH_FASTDDS)
  swarm_unit_test(mw_codec_fastdds_test SOURCES codec_fastdds_test.cpp
                  LIBS swarm::codec swarm::idl_fastdds)
endif()
if(SWARM_WITH_CYCLONEDDS)
  swarm_unit_test(mw_codec_cyclone_test SOURCES codec_cyclone_test.cpp
                  LIBS swarm::mw swarm_mw_cyclonedds_internal)
endif()
swarm_unit_test(mw_participant_test SOURCES participant_test.cpp LIBS swarm::mw)
