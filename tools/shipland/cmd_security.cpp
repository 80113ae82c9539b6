// `shipland security init|check|renew`: the DDS Security credentials of a deployment, and the
// --security options the other commands share.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "shipland/config/deployment.hpp"
#include "shipland/security/security.hpp"
#include "shipland/sim/topology.hpp"

namespace shipland::tools {
namespace {

struct InitOptions {
  std::string dir;
  std::string deploy;
  int days = 365;
  int domain = -1;
};

int RunInit(const InitOptions& o) {
  security::InitOptions init;
  init.dir = o.dir;
  init.days = o.days;
  init.domain = o.domain;
  if (!o.deploy.empty()) {
    try {
      const config::Deployment d = config::LoadDeploymentFile(o.deploy);
      if (init.domain < 0 && d.domain) init.domain = *d.domain;
      for (const auto& h : d.hosts) {
        if (!h.address.empty()) {
          init.peers.push_back(h.address);
        } else {
          spdlog::warn(
              "{}: host {} names an interface, not an address: add its address to every "
              "DIR/hosts/*/peers file",
              o.deploy, h.name);
        }
        std::vector<std::string> ids = d.On(h.name);
        // A component that may run a standby: the standby's identity beside it (it runs where
        // its component does unless the manifest places it elsewhere).
        const std::vector<std::string> known = security::IdentityNames();
        for (std::size_t i = 0, n = ids.size(); i < n; ++i) {
          const std::string standby = sim::topology::InstanceName(ids[i], 1);
          if (std::find(known.begin(), known.end(), standby) != known.end() &&
              std::find(ids.begin(), ids.end(), standby) == ids.end()) {
            ids.push_back(standby);
          }
        }
        // Every host may run a launch, a monitor and a bench.
        for (const char* n : {"monitor", "launch", "bench"}) ids.emplace_back(n);
        init.hosts.emplace_back(h.name, ids);
      }
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  }
  try {
    security::Init(init);
  } catch (const security::SecurityError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  spdlog::info("permissions and governance apply to {}",
               init.domain < 0 ? std::string("every DDS domain (0-232)")
                               : "DDS domain " + std::to_string(init.domain));
  return 0;
}

int RunCheck(const std::string& dir, double within_days) {
  std::vector<security::CertificateInfo> certs;
  try {
    certs = security::Check(dir);
  } catch (const security::SecurityError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  int soon = 0;
  for (const auto& c : certs) {
    const bool expiring = c.days_left < within_days;
    soon += expiring ? 1 : 0;
    std::printf("%s\n  subject %s\n  issuer  %s\n  expires %s (%s)\n", c.file.c_str(),
                c.subject.c_str(), c.issuer.c_str(), c.not_after.c_str(),
                c.days_left < 0 ? fmt::format("expired {:.0f} days ago", -c.days_left).c_str()
                                : fmt::format("in {:.0f} days{}", c.days_left,
                                              expiring ? ": within the limit" : "")
                                      .c_str());
  }
  std::fflush(stdout);
  if (soon > 0) {
    spdlog::error("{} of {} certificates expire within {} days: `shipland security renew {}`", soon,
                  certs.size(), within_days, dir);
    return 1;
  }
  spdlog::info("{} certificates, none expires within {} days", certs.size(), within_days);
  return 0;
}

int RunRenew(const std::string& dir, int days) {
  try {
    security::Renew(dir, days);
  } catch (const security::SecurityError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  return 0;
}

}  // namespace

void AddSecurityOptions(CLI::App& sub, std::string* dir, std::string* mode,
                        const std::string& what) {
  sub.add_option("--security", *dir,
                 "DDS Security: credentials from `shipland security init` (a host's directory, "
                 "or the init directory): " +
                     what + "; a missing, expired or wrongly signed file is refused (exit 2)");
  sub.add_option("--security-mode", *mode,
                 "with --security: which governance document applies: encrypt (default), sign, "
                 "message-encrypt, message-sign or clear-steps (docs/security.md, \"Protection "
                 "modes\")")
      ->check(CLI::IsMember(security::ModeNames()));
}

bool EnableSecurity(const std::string& dir, const std::string& mode, const std::string& identity) {
  if (dir.empty()) return true;
  try {
    security::Enable(dir, "local", identity,
                     security::ModeFromString(mode.empty() ? "encrypt" : mode));
  } catch (const security::SecurityError& e) {
    spdlog::error("{}", e.what());
    return false;
  }
  return true;
}

Action AddSecurityCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "security",
      "DDS Security credentials: two CAs (identity, permissions), one identity and one "
      "permissions document per process from the process table, the governance");
  sub->require_subcommand(1);
  auto init = std::make_shared<InitOptions>();
  auto which = std::make_shared<int>(0);
  CLI::App* i = sub->add_subcommand(
      "init",
      "create DIR/ca/ (the CA keys: keep it off the hosts) and DIR/hosts/HOST/ (what each host "
      "receives: the CA certificates, the governance, its processes' keys, certificates and "
      "permissions)");
  i->add_option("dir", init->dir, "a new directory")->required();
  i->add_option("--deploy", init->deploy,
                "deployment manifest: one directory per host with the identities of the "
                "processes it places there (default: one host, local, with every identity)")
      ->check(CLI::ExistingFile);
  i->add_option("--days", init->days, "how long the identities' certificates are valid")
      ->capture_default_str()
      ->check(CLI::Range(1, 36500));
  i->add_option("--domain", init->domain,
                "the DDS domain the permissions allow (default: the manifest's, else every)")
      ->check(CLI::Range(0, 232));
  i->callback([which] { *which = 1; });

  auto check_dir = std::make_shared<std::string>();
  auto within = std::make_shared<double>(30.0);
  CLI::App* c = sub->add_subcommand(
      "check",
      "print each certificate's subject, issuer and expiry; exit 1 when any expires within "
      "--within days");
  c->add_option("dir", *check_dir, "an init directory, or a host's")->required();
  c->add_option("--within", *within, "days")->capture_default_str()->check(CLI::Range(0.0, 1.0e6));
  c->callback([which] { *which = 2; });

  auto renew_dir = std::make_shared<std::string>();
  auto renew_days = std::make_shared<int>(365);
  CLI::App* r = sub->add_subcommand(
      "renew",
      "reissue every identity's key, certificate and permissions from the same CAs (then copy "
      "each hosts/HOST/ to its host again)");
  r->add_option("dir", *renew_dir, "the init directory (with ca/)")->required();
  r->add_option("--days", *renew_days, "how long the new certificates are valid")
      ->capture_default_str()
      ->check(CLI::Range(1, 36500));
  r->callback([which] { *which = 3; });

  return [=] {
    switch (*which) {
      case 1:
        return RunInit(*init);
      case 2:
        return RunCheck(*check_dir, *within);
      case 3:
        return RunRenew(*renew_dir, *renew_days);
    }
    return 2;
  };
}

}  // namespace shipland::tools
