// Issuing: the two CAs, one identity and permissions document per process, their renewal.
#include "shipland/security/security.hpp"

#include <arpa/inet.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "pki.hpp"
#include "shipland/sim/topology.hpp"

#include "security_internal.hpp"

namespace shipland::security {
namespace topo = sim::topology;
using namespace detail;

namespace detail {

// One identity's key, certificate and permissions document in dir/NAME/.
void IssueIdentity(const fs::path& host_dir, const std::string& name, const Authority& id_ca,
                   const Authority& perm_ca, int days, int domain) {
  const fs::path d = host_dir / name;
  MakeDir(d, fs::perms::owner_all);
  pki::Key key = pki::NewKey();
  const std::time_t now = std::time(nullptr);
  pki::Cert cert =
      pki::Issue({name}, key.get(), id_ca.cert.get(), id_ca.key.get(), now, days, false);
  pki::WriteKey((d / "key.pem").string(), key.get());
  pki::WriteCert((d / "cert.pem").string(), cert.get());
  const std::string xml =
      // Fast DDS reads the validity as local time (mktime): starting a day early keeps a host
      // west of UTC from refusing permissions issued minutes ago.
      PermissionsXml(name, pki::SubjectOf(cert.get()), pki::NotBefore(cert.get()) - 86400,
                     pki::NotAfter(cert.get()), domain);
  WriteText((d / "permissions.p7s").string(),
            pki::SignSmime(xml, perm_ca.cert.get(), perm_ca.key.get()));
}

void WriteCopyNote(const fs::path& host_dir, const std::string& host,
                   const std::vector<std::string>& ids) {
  std::string names;
  for (const auto& n : ids) names += (names.empty() ? "" : ", ") + n;
  WriteText((host_dir / "COPY.txt").string(),
            "Copy this directory whole to the host " + host +
                ", keeping its modes, for example\n"
                "  scp -rp " +
                host_dir.string() + " " + host +
                ":/etc/shipland/security\n"
                "and start shipland there with --security /etc/shipland/security (or\n"
                "`security: /etc/shipland/security` in the deployment manifest).\n"
                "It holds the keys of: " +
                names +
                ".\n"
                "Never copy the ca/ directory beside hosts/: it holds the CA keys.\n");
}

Authority LoadAuthority(const fs::path& ca_dir, const std::string& stem) {
  return {pki::ReadCert((ca_dir / (stem + ".pem")).string()),
          pki::ReadKey((ca_dir / (stem + ".key")).string())};
}

}  // namespace detail

// The governance document of every mode, signed by the permissions CA.
std::map<Mode, std::string> SignedGovernance(int domain, const Authority& perm_ca) {
  std::map<Mode, std::string> out;
  for (const Mode m : Modes()) {
    out[m] = pki::SignSmime(GovernanceXml(m, domain), perm_ca.cert.get(), perm_ca.key.get());
  }
  return out;
}

void Init(const InitOptions& o) {
  if (o.days < 1) throw SecurityError("--days " + std::to_string(o.days) + ": at least 1");
  const fs::path dir = fs::absolute(o.dir);
  const fs::path ca_dir = dir / "ca";
  if (fs::exists(ca_dir)) {
    throw SecurityError(ca_dir.string() +
                        ": exists already (an earlier init): use `shipland security renew " +
                        o.dir + "` to reissue the certificates, or another directory");
  }
  Policy policy{o.domain, o.hosts, o.peers};
  if (policy.hosts.empty()) policy.hosts.emplace_back("local", IdentityNames());
  MakeDir(ca_dir, fs::perms::owner_all);
  // The CAs outlive the identities they issue: ten years, or the identities' days if longer.
  const int ca_days = std::max(3650, o.days);
  const std::time_t now = std::time(nullptr);
  Authority id_ca{nullptr, pki::NewKey()};
  id_ca.cert =
      pki::Issue({"shipland identity CA"}, id_ca.key.get(), nullptr, nullptr, now, ca_days, true);
  Authority perm_ca{nullptr, pki::NewKey()};
  // The permissions CA signs the governance and permissions documents itself.
  perm_ca.cert = pki::Issue({"shipland permissions CA"}, perm_ca.key.get(), nullptr, nullptr, now,
                            ca_days, true, true);
  pki::WriteKey((ca_dir / "identity_ca.key").string(), id_ca.key.get());
  pki::WriteCert((ca_dir / kIdentityCa).string(), id_ca.cert.get());
  pki::WriteKey((ca_dir / "permissions_ca.key").string(), perm_ca.key.get());
  pki::WriteCert((ca_dir / kPermissionsCa).string(), perm_ca.cert.get());
  WritePolicy(ca_dir / "policy.yaml", policy, o.days);
  const std::map<Mode, std::string> governance = SignedGovernance(policy.domain, perm_ca);
  for (const auto& [host, ids] : policy.hosts) {
    const fs::path h = dir / "hosts" / host;
    MakeDir(h, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
    pki::WriteCert((h / kIdentityCa).string(), id_ca.cert.get());
    pki::WriteCert((h / kPermissionsCa).string(), perm_ca.cert.get());
    for (const auto& [m, doc] : governance) WriteText((h / GovernanceFile(m)).string(), doc);
    for (const auto& id : ids) IssueIdentity(h, id, id_ca, perm_ca, o.days, policy.domain);
    WritePeers(h, policy.peers);
    WriteCopyNote(h, host, ids);
    std::string names;
    for (const auto& n : ids) names += (names.empty() ? "" : " ") + n;
    spdlog::info("{}: for host {}: {}", h.string(), host, names);
  }
  spdlog::info("{}: the identity CA and the permissions CA (keep this directory off the hosts)",
               ca_dir.string());
  spdlog::info("certificates valid for {} days (until {}), the CAs for {} days", o.days,
               Date(now + static_cast<std::time_t>(o.days) * 86400), ca_days);
}

void Renew(const std::string& dir_arg, int days) {
  if (days < 1) throw SecurityError("--days " + std::to_string(days) + ": at least 1");
  const fs::path dir = fs::absolute(dir_arg);
  const fs::path ca_dir = dir / "ca";
  if (!fs::exists(ca_dir / "policy.yaml")) {
    throw SecurityError((ca_dir / "policy.yaml").string() +
                        ": missing: renew needs the directory `shipland security init` made, "
                        "with its ca/");
  }
  const Policy policy = ReadPolicy(ca_dir / "policy.yaml");
  const Authority id_ca = LoadAuthority(ca_dir, "identity_ca");
  const Authority perm_ca = LoadAuthority(ca_dir, "permissions_ca");
  const std::time_t now = std::time(nullptr);
  for (const Authority* ca : {&id_ca, &perm_ca}) {
    if (pki::NotAfter(ca->cert.get()) < now + static_cast<std::time_t>(days) * 86400) {
      spdlog::warn("{} expires on {}, before the certificates it issues now",
                   pki::SubjectOf(ca->cert.get()), Date(pki::NotAfter(ca->cert.get())));
    }
  }
  int issued = 0;
  // The governance again too: a directory made before a protection mode existed gains it.
  const std::map<Mode, std::string> governance = SignedGovernance(policy.domain, perm_ca);
  for (const auto& [host, ids] : policy.hosts) {
    const fs::path h = dir / "hosts" / host;
    for (const auto& [m, doc] : governance) WriteText((h / GovernanceFile(m)).string(), doc);
    for (const auto& id : ids) {
      IssueIdentity(h, id, id_ca, perm_ca, days, policy.domain);
      ++issued;
    }
    spdlog::info("{}: {} identities reissued; copy it to {} again", h.string(), ids.size(), host);
  }
  spdlog::info("{} certificates and permissions reissued, valid until {}", issued,
               Date(now + static_cast<std::time_t>(days) * 86400));
}

}  // namespace shipland::security
