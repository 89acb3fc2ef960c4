// The generated wire types and the PubSubType that carries each one.
#pragma once

#include "AccountsPubSubTypes.h"
#include "BookingPubSubTypes.h"
#include "CommonPubSubTypes.h"
#include "DialogPubSubTypes.h"
#include "FleetPubSubTypes.h"
#include "SimPubSubTypes.h"

namespace cobot::dds {

template <typename T>
struct PubSubTypeOf;

#define COBOT_DDS_TYPE(T)                   \
  template <>                               \
  struct PubSubTypeOf<cobot::msg::T> {      \
    using type = cobot::msg::T##PubSubType; \
  }

COBOT_DDS_TYPE(BookingRequest);
COBOT_DDS_TYPE(BookingReply);
COBOT_DDS_TYPE(CancelRequest);
COBOT_DDS_TYPE(CancelReply);
COBOT_DDS_TYPE(QueryRequest);
COBOT_DDS_TYPE(QueryReply);
COBOT_DDS_TYPE(SessionRequest);
COBOT_DDS_TYPE(SessionReply);
COBOT_DDS_TYPE(UserRequest);
COBOT_DDS_TYPE(UserReply);
COBOT_DDS_TYPE(AuditRequest);
COBOT_DDS_TYPE(AuditReply);
COBOT_DDS_TYPE(RobotSchedule);
COBOT_DDS_TYPE(RobotStatus);
COBOT_DDS_TYPE(TaskEvent);
COBOT_DDS_TYPE(SetPoseRequest);
COBOT_DDS_TYPE(SetPoseReply);
COBOT_DDS_TYPE(DialogInput);
COBOT_DDS_TYPE(DialogOutput);
COBOT_DDS_TYPE(SimClock);
COBOT_DDS_TYPE(LaserScan);
COBOT_DDS_TYPE(Odometry);
COBOT_DDS_TYPE(VelocityCommand);
COBOT_DDS_TYPE(PasserbyState);
COBOT_DDS_TYPE(GroundTruthPose);

#undef COBOT_DDS_TYPE

}  // namespace cobot::dds
