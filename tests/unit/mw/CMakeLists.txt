# One binary: the codec, its byte equality with each built vendor's own serializer, and the
# participant factory.
set(mw_unit_sources codec_test.cpp participant_test.cpp)
set(mw_unit_libs swarm::codec swarm::mw)
if(SWARM_WITH_FASTDDS)
  list(APPEND mw_unit_sources codec_fastdds_test.cpp)
  list(APPEND mw_unit_libs swarm::idl_fastdds)
endif()
if(SWARM_WITH_CYCLONEDDS)
  list(APPEND mw_unit_sources codec_cyclone_test.cpp)
  list(APPEND mw_unit_libs swarm_mw_cyclonedds_internal)
endif()
swarm_unit_test(mw_unit_test SOURCES ${mw_unit_sources} LIBS ${mw_unit_libs})

# The Fast DDS backend's private headers in a binary of their own: the Cyclone test above reaches
# the Cyclone backend's qos_map.hpp by the same name.
if(SWARM_WITH_FASTDDS)
  swarm_unit_test(fastdds_knobs_unit_test SOURCES fastdds_knobs_test.cpp
                  LIBS swarm_mw_fastdds_internal)
endif()
