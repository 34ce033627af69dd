# Team communication: IDL types (fastddsgen at build time), the DDS transport,
# the GameController link and slat-net.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# Generated code goes to the build tree only and is built without our
# warnings; its headers come in as SYSTEM.
set(SLAT_NET_IDL ${CMAKE_CURRENT_SOURCE_DIR}/idl/TeamMessage.idl)
set(SLAT_NET_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SLAT_NET_GEN_SOURCES
  ${SLAT_NET_GEN}/TeamMessage.cxx ${SLAT_NET_GEN}/TeamMessagePubSubTypes.cxx)
add_custom_command(
  OUTPUT ${SLAT_NET_GEN_SOURCES} ${SLAT_NET_GEN}/TeamMessage.h ${SLAT_NET_GEN}/TeamMessagePubSubTypes.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SLAT_NET_GEN}
  COMMAND ${FASTDDSGEN} -replace -d ${SLAT_NET_GEN} ${SLAT_NET_IDL}
  DEPENDS ${SLAT_NET_IDL}
  COMMENT "fastddsgen TeamMessage.idl"
  VERBATIM)
add_library(slat_net_idl STATIC ${SLAT_NET_GEN_SOURCES})
target_include_directories(slat_net_idl SYSTEM PUBLIC ${SLAT_NET_GEN})
target_link_libraries(slat_net_idl PUBLIC fastrtps fastcdr)
set_target_properties(slat_net_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The team measurement as a board type, for perception (which writes it)
# without linking Fast DDS.
add_library(slat_net_types STATIC src/board.cpp)
add_library(slat::net_types ALIAS slat_net_types)
target_include_directories(slat_net_types PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(slat_net_types PUBLIC slat::shm slat::runtime)
slat_warnings(slat_net_types)

# The GameController's packets and UDP, without DDS (the sim's GameController uses them).
slat_library(net_gamecontroller
  SOURCES src/gamecontroller.cpp src/udp.cpp
  DEPS slat::net_types slat::runtime)

slat_library(net
  SOURCES src/config.cpp src/validate.cpp src/team_tracker.cpp src/convert.cpp src/transport.cpp
          src/dds_transport.cpp src/compact.cpp src/budget.cpp src/spl_transport.cpp
          src/lockstep_delivery.cpp
  DEPS slat::core slat::shm slat::runtime slat::net_gamecontroller slat_net_idl)

slat_executable(slat-net SOURCES src/main.cpp DEPS slat::net slat::runtime)
