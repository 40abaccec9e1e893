// pfc_nodelet_loader TYPE MANAGER [ARGS...]: loads one nodelet into a running manager, like
// `nodelet load`, and exits when that manager is gone, so that roslaunch respawns it into the
// manager's successor (vehicle.launch respawn:=true, docs/faults.md "stack_restart").
//
// `nodelet load` ties loader and nodelet by a bond with a 4 s heartbeat timeout (wall clock). It
// failed both ways here: in a stack restart the timeout did not fire for some loaders (their
// nodelets were never loaded into the respawned manager, the vehicle never answered), and under
// load it fired spuriously (a world recorder unloaded mid-run; the same is known of flight
// stacks elsewhere: a nodelet unloaded in flight). This loader makes no bond. It watches the
// manager's registration at the master and its process instead: unregistered, registered under
// another XML-RPC URI (a new process of the same name), or its pid gone means the manager this
// nodelet lived in is gone. The price: a loader killed by SIGKILL leaves its nodelet loaded; the
// respawned loader unloads that one first (the manager's `list` names it).
#include <nodelet/NodeletList.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <ros/xmlrpc_manager.h>
#include <signal.h>
#include <unistd.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

std::atomic<bool> g_shutdown_requested{false};

void onSignal(int) {
  g_shutdown_requested = true;
}

// `rosnode kill` and roslaunch call the node's XML-RPC shutdown: unload first, as on SIGINT.
void onShutdownRequest(XmlRpc::XmlRpcValue& params, XmlRpc::XmlRpcValue& result) {
  result = ros::xmlrpc::responseInt(1, "", 0);
  g_shutdown_requested = true;
}

const char* const kUsage =
    "usage: pfc_nodelet_loader TYPE MANAGER [MY_ARGV...] [ROS remappings]\n"
    "Loads nodelet TYPE (e.g. passive_force_control/HardwareBridge) into nodelet manager MANAGER\n"
    "under this node's name, with this node's remappings and private parameters, like\n"
    "`nodelet load`. Exits (status 0) when the manager is gone: unregistered at the master, or\n"
    "registered again by another process (new URI or pid); with roslaunch respawn=\"true\" the\n"
    "loader then loads the nodelet into the new manager. No bond: a nodelet of the same name left\n"
    "in the manager (its loader was killed) is unloaded first. On SIGINT/SIGTERM/shutdown it\n"
    "unloads the nodelet and exits.\n"
    "Parameter ~watch_period (s, default 0.5, in (0, 5]): how often the manager is checked.\n";

/// The manager's identity: its XML-RPC URI at the master and its pid. Empty URI = not there.
struct ManagerIdentity {
  std::string uri;
  int pid = -1;
  bool operator==(const ManagerIdentity& o) const { return uri == o.uri && pid == o.pid; }
};

/// The manager's URI at the master; empty when it is not registered.
std::string registeredUri(const std::string& manager) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = manager;
  if (!ros::master::execute("lookupNode", args, result, payload, false) ||
      payload.getType() != XmlRpc::XmlRpcValue::TypeString) {
    return "";
  }
  return static_cast<std::string>(payload);
}

/// URI and pid (XML-RPC getPid of the process at that URI). Empty URI = not registered or
/// nobody answers there (a dead process's registration).
ManagerIdentity lookUp(const std::string& manager) {
  ManagerIdentity id;
  const std::string uri = registeredUri(manager);
  std::string host;
  uint32_t port = 0;
  if (uri.empty() || !ros::network::splitURI(uri, host, port)) return id;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) ||
      pid_result.getType() != XmlRpc::XmlRpcValue::TypeArray || pid_result.size() != 3 ||
      pid_result[2].getType() != XmlRpc::XmlRpcValue::TypeInt) {
    return id;
  }
  id.uri = uri;
  id.pid = static_cast<int>(pid_result[2]);
  return id;
}

/// Still the manager the nodelet was loaded into? Asks the master (not the manager: no wake-up
/// of the flight process per check), and, when that pid is a process of this machine (a
/// manager and its loaders run together), the kernel. Otherwise asks the manager's getPid.
bool stillThere(const std::string& manager, const ManagerIdentity& loaded_into, bool local) {
  if (!local) return lookUp(manager) == loaded_into;
  return registeredUri(manager) == loaded_into.uri && ::kill(loaded_into.pid, 0) == 0;
}

void unloadFrom(ros::NodeHandle& nh, const std::string& manager, const std::string& name) {
  nodelet::NodeletUnload unload;
  unload.request.name = name;
  ros::ServiceClient client = nh.serviceClient<nodelet::NodeletUnload>(manager + "/unload_nodelet");
  if (!client.call(unload) || !unload.response.success) {
    ROS_WARN("%s: could not unload from %s", name.c_str(), manager.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::fputs(kUsage, stdout);
      return 0;
    }
  }
  ros::init(argc, argv, "pfc_nodelet_loader", ros::init_options::NoSigintHandler);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  if (args.size() < 3) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  const std::string type = args[1];
  const std::string manager = ros::names::resolve(args[2]);
  const std::vector<std::string> my_argv(args.begin() + 3, args.end());
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  double watch_period = 0.5;
  // A value of another type (a string, a bool) is refused, not replaced by the default.
  if (pnh.hasParam("watch_period") && !pnh.getParam("watch_period", watch_period)) {
    ROS_FATAL(
        "%s: ~watch_period must be a number of seconds in (0, 5], got a value of another "
        "type",
        ros::this_node::getName().c_str());
    return 2;
  }
  if (!(watch_period > 0.0 && watch_period <= 5.0)) {
    ROS_FATAL("%s: ~watch_period must be in (0, 5] s, got %g", ros::this_node::getName().c_str(),
              watch_period);
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  ros::XMLRPCManager::instance()->unbind("shutdown");
  ros::XMLRPCManager::instance()->bind("shutdown", onShutdownRequest);

  const std::string name = ros::this_node::getName();
  nodelet::NodeletLoad load;
  load.request.name = name;
  load.request.type = type;
  for (const auto& remap : ros::names::getRemappings()) {
    load.request.remap_source_args.push_back(remap.first);
    load.request.remap_target_args.push_back(remap.second);
  }
  load.request.my_argv = my_argv;
  // No bond_id: no bond (see the top of this file).

  ros::ServiceClient load_client =
      nh.serviceClient<nodelet::NodeletLoad>(manager + "/load_nodelet");
  ROS_INFO("Loading nodelet %s of type %s into %s", name.c_str(), type.c_str(), manager.c_str());
  while (!g_shutdown_requested && !load_client.waitForExistence(ros::Duration(1.0))) {
    ROS_INFO_THROTTLE(10.0, "%s: waiting for %s/load_nodelet", name.c_str(), manager.c_str());
  }
  if (g_shutdown_requested) {
    ros::shutdown();
    return 0;
  }
  // A nodelet of this name left by a killed loader (no bond unloaded it): unload it first.
  nodelet::NodeletList list;
  if (ros::service::call(manager + "/list", list) &&
      std::find(list.response.nodelets.begin(), list.response.nodelets.end(), name) !=
          list.response.nodelets.end()) {
    ROS_WARN("%s: %s still holds a nodelet of this name (its loader died): unloading it first",
             name.c_str(), manager.c_str());
    unloadFrom(nh, manager, name);
  }
  // The identity before and after the call: a manager that restarted in between would hold no
  // nodelet of ours, so that load counts as failed (roslaunch retries with respawn).
  const ManagerIdentity before = lookUp(manager);
  if (!load_client.call(load) || !load.response.success) {
    ROS_FATAL("Failed to load nodelet %s of type %s into %s", name.c_str(), type.c_str(),
              manager.c_str());
    ros::shutdown();
    return 1;
  }
  const ManagerIdentity loaded_into = lookUp(manager);
  if (before.uri.empty() || !(before == loaded_into)) {
    ROS_ERROR("%s: %s changed while loading (uri %s pid %d -> uri %s pid %d): exiting",
              name.c_str(), manager.c_str(), before.uri.c_str(), before.pid,
              loaded_into.uri.c_str(), loaded_into.pid);
    ros::shutdown();
    return 1;
  }
  const bool local = ::kill(loaded_into.pid, 0) == 0;

  bool manager_gone = false;
  ros::WallTime next_check = ros::WallTime::now() + ros::WallDuration(watch_period);
  while (!g_shutdown_requested) {
    if (ros::WallTime::now() >= next_check) {
      next_check += ros::WallDuration(watch_period);
      if (!stillThere(manager, loaded_into, local)) {
        ROS_WARN("%s: %s (pid %d) is gone, exiting so that the nodelet is loaded again",
                 name.c_str(), manager.c_str(), loaded_into.pid);
        manager_gone = true;
        break;
      }
    }
    ros::WallDuration(0.1).sleep();
  }
  if (!manager_gone) unloadFrom(nh, manager, name);
  ros::shutdown();
  return 0;
}
