#include "common/dds/convert.h"

#include "common/dds/node.h"
#include "common/dds/wire_enum.h"

namespace cobot::dds {

void checkIdLength(const std::string& id, std::size_t limit) {
  if (id.size() > limit)
    throw DdsError("id '" + id.substr(0, 16) + "...' is " + std::to_string(id.size()) +
                   " bytes; the wire allows at most " + std::to_string(limit));
}

void convert(const Pose2& in, msg::Pose2D& out) {
  out.x(in.x);
  out.y(in.y);
  out.theta(in.theta);
}

void convert(const msg::Pose2D& in, Pose2& out) { out = Pose2{in.x(), in.y(), in.theta()}; }

void convert(const Task& in, msg::TaskDescriptor& out) {
  out.id(in.id);
  out.task_type(static_cast<msg::TaskType>(in.type));
  out.start_location(in.start_location);
  out.destination(in.destination);
  out.start_time_ms(in.window_start);
  out.end_time_ms(in.window_end);
  out.object_name(in.object);
  out.owner_name(in.owner_name);
  out.owner_email(in.owner_email);
  out.message(in.message);
  out.stops().clear();
  for (const auto& s : in.stops) {
    msg::TaskStop stop;
    stop.place(s.place);
    stop.action(static_cast<msg::StopAction>(s.action));
    stop.object_name(s.object);
    out.stops().push_back(stop);
  }
  out.priority(in.priority);
  out.status(static_cast<msg::TaskStatus>(in.status));
  out.robot_id(in.robot);
  out.planned_start_ms(in.planned_start);
  out.planned_end_ms(in.planned_end);
}

void convert(const msg::TaskDescriptor& in, Task& out) {
  out.id = in.id();
  // An out-of-range type stays out of range so that validateTask names it.
  out.type = static_cast<TaskType>(static_cast<int>(in.task_type()));
  out.start_location = in.start_location();
  out.destination = in.destination();
  out.window_start = in.start_time_ms();
  out.window_end = in.end_time_ms();
  out.object = in.object_name();
  out.owner_name = in.owner_name();
  out.owner_email = in.owner_email();
  out.message = in.message();
  out.stops.clear();
  for (const auto& s : in.stops())
    out.stops.push_back(
        {s.place(), enumFromWire(s.action(), StopAction::Dropoff, StopAction::Dropoff), s.object_name()});
  out.priority = in.priority();
  out.status = enumFromWire(in.status(), TaskStatus::Failed, TaskStatus::Pending);
  out.robot = in.robot_id();
  out.planned_start = in.planned_start_ms();
  out.planned_end = in.planned_end_ms();
}

void convert(const BookingRequest& in, msg::BookingRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.token(in.token);
  out.mode(static_cast<msg::BookingMode>(in.mode));
  out.robot_id(in.robot);
  convert(in.task, out.task());
}

void convert(const msg::BookingRequest& in, BookingRequest& out) {
  out = {};  // identity and via_robot are the adapter's, never the wire's
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.token = in.token();
  out.mode = enumFromWire(in.mode(), BookingMode::AfterCurrent, BookingMode::Window);
  out.robot = in.robot_id();
  convert(in.task(), out.task);
}

void convert(const BookingReply& in, msg::BookingReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  out.field(in.field);
  out.task_id(in.task_id);
  out.robot_id(in.robot);
  out.planned_start_ms(in.planned_start);
  out.planned_end_ms(in.planned_end);
  out.earliest_fit_ms(in.earliest_fit);
  out.earliest_fit_proven(in.earliest_fit_proven);
  out.no_fit_reason(in.no_fit_reason);
}

void convert(const msg::BookingReply& in, BookingReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  out.field = in.field();
  out.task_id = in.task_id();
  out.robot = in.robot_id();
  out.planned_start = in.planned_start_ms();
  out.planned_end = in.planned_end_ms();
  out.earliest_fit = in.earliest_fit_ms();
  out.earliest_fit_proven = in.earliest_fit_proven();
  out.no_fit_reason = in.no_fit_reason();
}

void convert(const CancelRequest& in, msg::CancelRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.token(in.token);
  out.task_id(in.task_id);
  out.robot_id(in.robot);
  out.requester(in.requester);
  out.pin(in.pin);
}

void convert(const msg::CancelRequest& in, CancelRequest& out) {
  out = {};  // identity and via_robot are the adapter's, never the wire's
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.token = in.token();
  out.task_id = in.task_id();
  out.robot = in.robot_id();
  out.requester = in.requester();
  out.pin = in.pin();
}

void convert(const CancelReply& in, msg::CancelReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  out.field(in.field);
  out.task_id(in.task_id);
  out.owner_name(in.owner_name);
}

void convert(const msg::CancelReply& in, CancelReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  out.field = in.field();
  out.task_id = in.task_id();
  out.owner_name = in.owner_name();
}

void convert(const QueryRequest& in, msg::QueryRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.token(in.token);
  out.kind(static_cast<msg::QueryKind>(in.kind));
  out.robot_filter(in.robot_filter);
  out.status_filter(in.status_filter);
}

void convert(const msg::QueryRequest& in, QueryRequest& out) {
  out = {};  // identity and via_robot are the adapter's, never the wire's
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.token = in.token();
  out.kind = enumFromWire(in.kind(), QueryKind::Users, QueryKind::Ping);
  out.robot_filter = in.robot_filter();
  out.status_filter = in.status_filter();
}

void convert(const QueryReply& in, msg::QueryReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  out.server_name(in.server_name);
  out.server_time_ms(in.server_time);
  out.tasks().resize(in.tasks.size());
  for (std::size_t i = 0; i < in.tasks.size(); ++i) convert(in.tasks[i], out.tasks()[i]);
  out.users().clear();
  for (const auto& u : in.users) {
    msg::UserInfo user;
    user.name(u.name);
    user.email(u.email);
    user.administrator(u.administrator);
    out.users().push_back(user);
  }
  out.robots(in.robots);
}

void convert(const msg::QueryReply& in, QueryReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  out.server_name = in.server_name();
  out.server_time = in.server_time_ms();
  out.tasks.resize(in.tasks().size());
  for (std::size_t i = 0; i < in.tasks().size(); ++i) convert(in.tasks()[i], out.tasks[i]);
  out.users.clear();
  for (const auto& u : in.users()) out.users.push_back({u.name(), u.email(), u.administrator()});
  out.robots = in.robots();
}

void convert(const RobotSchedule& in, msg::RobotSchedule& out) {
  setId(out.robot_id(), in.robot);
  out.revision(in.revision);
  out.computed_at_ms(in.computed_at);
  out.tasks().resize(in.tasks.size());
  for (std::size_t i = 0; i < in.tasks.size(); ++i) convert(in.tasks[i], out.tasks()[i]);
}

void convert(const msg::RobotSchedule& in, RobotSchedule& out) {
  out.robot = in.robot_id();
  out.revision = in.revision();
  out.computed_at = in.computed_at_ms();
  out.tasks.resize(in.tasks().size());
  for (std::size_t i = 0; i < in.tasks().size(); ++i) convert(in.tasks()[i], out.tasks[i]);
}

void convert(const RobotStatus& in, msg::RobotStatus& out) {
  setId(out.robot_id(), in.robot);
  out.stamp_ms(in.stamp);
  convert(in.pose, out.pose());
  out.pose_confidence(in.pose_confidence);
  out.mode(static_cast<msg::RobotMode>(in.mode));
  out.current_task_id(in.current_task);
  out.current_task_type(static_cast<msg::TaskType>(in.current_task_type));
  out.current_action(in.current_action);
  out.destination(in.destination);
  out.eta_ms(in.eta);
  out.objects_carried(in.objects_carried);
  out.schedule_revision(in.schedule_revision);
}

void convert(const msg::RobotStatus& in, RobotStatus& out) {
  out.robot = in.robot_id();
  out.stamp = in.stamp_ms();
  convert(in.pose(), out.pose);
  out.pose_confidence = in.pose_confidence();
  out.mode = enumFromWire(in.mode(), RobotMode::Fault, RobotMode::Fault);
  out.current_task = in.current_task_id();
  out.current_task_type = enumFromWire(in.current_task_type(), TaskType::MultiObjectDeliver, TaskType::GoToLocation);
  out.current_action = in.current_action();
  out.destination = in.destination();
  out.eta = in.eta_ms();
  out.objects_carried = in.objects_carried();
  out.schedule_revision = in.schedule_revision();
}

void convert(const TaskEvent& in, msg::TaskEvent& out) {
  out.robot_id(in.robot);
  out.task_id(in.task_id);
  out.kind(static_cast<msg::TaskEventKind>(in.kind));
  out.action_index(in.action_index);
  out.action(in.action);
  out.detail(in.detail);
  out.stamp_ms(in.stamp);
}

void convert(const msg::TaskEvent& in, TaskEvent& out) {
  out.robot = in.robot_id();
  out.task_id = in.task_id();
  out.kind = enumFromWire(in.kind(), TaskEventKind::Preempted, TaskEventKind::ActionProgress);
  out.action_index = in.action_index();
  out.action = in.action();
  out.detail = in.detail();
  out.stamp = in.stamp_ms();
}

void convert(const SetPoseRequest& in, msg::SetPoseRequest& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.robot_id(in.robot);
  convert(in.pose, out.pose());
  out.sigma_xy(in.sigma_xy);
  out.sigma_theta(in.sigma_theta);
}

void convert(const msg::SetPoseRequest& in, SetPoseRequest& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.robot = in.robot_id();
  convert(in.pose(), out.pose);
  out.sigma_xy = in.sigma_xy();
  out.sigma_theta = in.sigma_theta();
}

void convert(const SetPoseReply& in, msg::SetPoseReply& out) {
  out.client_id(in.client_id);
  out.request_id(in.request_id);
  out.robot_id(in.robot);
  out.status(static_cast<msg::ReplyStatus>(in.status));
  out.reason(in.reason);
  convert(in.pose, out.pose());
}

void convert(const msg::SetPoseReply& in, SetPoseReply& out) {
  out.client_id = in.client_id();
  out.request_id = in.request_id();
  out.robot = in.robot_id();
  out.status = enumFromWire(in.status(), ReplyStatus::Error, ReplyStatus::Error);
  out.reason = in.reason();
  convert(in.pose(), out.pose);
}

}  // namespace cobot::dds
