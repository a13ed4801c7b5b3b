# adaptarm_stack: the stack policy every process shares, beside the transport: the settings all
# processes of one stack agree on, who is in it (roster), each topic's QoS in the stack's clock
# mode, stack time, the shutdown flag, the bounds of the flush before exit, the scenario schedule
# codec. No node, no vendor: the report, the bridge and the nodes build on it.
adaptarm_add_library(stack STATIC
  SOURCES src/settings.cpp src/roster.cpp src/stack_qos.cpp src/stamps.cpp src/shutdown.cpp src/schedule_codec.cpp
  PUBLIC adaptarm::transport adaptarm::config adaptarm::plant
  INSTALL)
