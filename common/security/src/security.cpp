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

namespace shipland::security {
namespace fs = std::filesystem;
namespace topo = sim::topology;

namespace {

constexpr const char* kIdentityCa = "identity_ca.pem";
constexpr const char* kPermissionsCa = "permissions_ca.pem";
constexpr const char* kBenchPing = "shipland_bench/ping";
constexpr const char* kBenchPong = "shipland_bench/pong";

std::string GovernanceFile(Mode m) {
  return std::string("governance_") + ToString(m) + ".p7s";
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SecurityError(path + ": cannot read: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw SecurityError(path + ": cannot write");
}

std::string UtcTime(std::time_t t, const char* format) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, format, &tm);
  return buf;
}
// For people: "2027-12-15 12:00:00 UTC"; for a permissions document (in UTC).
std::string Date(std::time_t t) {
  return UtcTime(t, "%Y-%m-%d %H:%M:%S UTC");
}
std::string XmlTime(std::time_t t) {
  return UtcTime(t, "%Y-%m-%dT%H:%M:%S");
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string DomainsXml(int domain, const std::string& indent) {
  if (domain < 0) {
    return indent + "<domains><id_range><min>0</min><max>232</max></id_range></domains>\n";
  }
  return indent + "<domains><id>" + std::to_string(domain) + "</id></domains>\n";
}

// The DDS Security governance: nobody unauthenticated, join access control, discovery and
// liveliness protected, every topic's submessages (the sample with its metadata) encrypted, or
// signed, with read and write access control. The payload is not protected a second time
// (data_protection_kind NONE): the submessage protection covers it already, and measured on the
// reference machine (`shipland bench --only pingpong --security`), one hop cost 2.2x the
// unsecured one with the submessage encrypted, 2.6x with payload and submessage both; payload
// SIGN does not decode in Fast DDS 2.9.1 ("Error decoding encoded payload").
std::string GovernanceXml(Mode mode, int domain) {
  const std::string kind = mode == Mode::kEncrypt ? "ENCRYPT" : "SIGN";
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
      "  <domain_access_rules>\n"
      "    <domain_rule>\n";
  x += DomainsXml(domain, "      ");
  x += "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
       "      <enable_join_access_control>true</enable_join_access_control>\n"
       "      <discovery_protection_kind>" +
       kind +
       "</discovery_protection_kind>\n"
       "      <liveliness_protection_kind>" +
       kind +
       "</liveliness_protection_kind>\n"
       "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
       "      <topic_access_rules>\n"
       "        <topic_rule>\n"
       "          <topic_expression>*</topic_expression>\n"
       "          <enable_discovery_protection>true</enable_discovery_protection>\n"
       "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
       "          <enable_read_access_control>true</enable_read_access_control>\n"
       "          <enable_write_access_control>true</enable_write_access_control>\n"
       "          <metadata_protection_kind>" +
       kind +
       "</metadata_protection_kind>\n"
       "          <data_protection_kind>NONE</data_protection_kind>\n"
       "        </topic_rule>\n"
       "      </topic_access_rules>\n"
       "    </domain_rule>\n"
       "  </domain_access_rules>\n"
       "</dds>\n";
  return x;
}

std::string TopicsXml(const char* what, const std::vector<std::string>& topics) {
  if (topics.empty()) return "";
  std::string x = "        <" + std::string(what) + ">\n          <topics>\n";
  for (const auto& t : topics) x += "            <topic>" + XmlEscape(t) + "</topic>\n";
  return x + "          </topics>\n        </" + what + ">\n";
}

std::string PermissionsXml(const std::string& identity, const std::string& subject,
                           std::time_t not_before, std::time_t not_after, int domain) {
  const Grant g = GrantOf(identity);
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n"
      "  <permissions>\n"
      "    <grant name=\"" +
      identity +
      "\">\n"
      "      <subject_name>" +
      XmlEscape(subject) +
      "</subject_name>\n"
      "      <validity>\n"
      "        <not_before>" +
      XmlTime(not_before) +
      "</not_before>\n"
      "        <not_after>" +
      XmlTime(not_after) +
      "</not_after>\n"
      "      </validity>\n"
      "      <allow_rule>\n";
  x += DomainsXml(domain, "        ");
  x += TopicsXml("publish", g.publish);
  x += TopicsXml("subscribe", g.subscribe);
  x += "      </allow_rule>\n"
       "      <default>DENY</default>\n"
       "    </grant>\n"
       "  </permissions>\n"
       "</dds>\n";
  return x;
}

void MakeDir(const fs::path& p, fs::perms mode) {
  std::error_code ec;
  fs::create_directories(p, ec);
  if (ec) throw SecurityError(p.string() + ": cannot create: " + ec.message());
  fs::permissions(p, mode, ec);
}

struct Authority {
  pki::Cert cert;
  pki::Key key;
};

struct Policy {
  int domain = -1;
  std::vector<std::pair<std::string, std::vector<std::string>>> hosts;
  std::vector<std::string> peers;
};

void WritePeers(const fs::path& host_dir, const std::vector<std::string>& peers) {
  std::string text =
      "# The IPv4 addresses of the deployment's hosts: secured participants find each other by\n"
      "# unicast to these (one per line). Edit when a host's address changes.\n";
  for (const auto& p : peers.empty() ? std::vector<std::string>{"127.0.0.1"} : peers) {
    text += p + "\n";
  }
  WriteText((host_dir / "peers").string(), text);
}

// The addresses of DIR/peers. Throws SecurityError naming the file (and the line) when it is
// missing, when a line is not an IPv4 address, or when it names none: a secured participant
// finds its peers only through them, and would otherwise wait for nobody.
std::vector<std::string> ReadPeers(const fs::path& host_dir) {
  const std::string path = (host_dir / "peers").string();
  std::ifstream in(path);
  if (!in) {
    throw SecurityError(path + ": " + (errno == ENOENT ? "missing" : std::strerror(errno)) +
                        " (the hosts' IPv4 addresses, one per line, as shipland security init "
                        "writes it)");
  }
  std::vector<std::string> out;
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    line.erase(0, line.find_first_not_of(" \t"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line.empty()) continue;
    in_addr a{};
    if (inet_pton(AF_INET, line.c_str(), &a) != 1) {
      throw SecurityError(path + ":" + std::to_string(number) + ": '" + line +
                          "' is not an IPv4 address (one per line, e.g. 10.77.0.2)");
    }
    out.push_back(line);
  }
  if (out.empty()) {
    throw SecurityError(path +
                        ": names no address: a secured participant finds its peers only "
                        "through these (one IPv4 address per line, 127.0.0.1 on one host)");
  }
  return out;
}

void WritePolicy(const fs::path& path, const Policy& p, int days) {
  YAML::Emitter e;
  e << YAML::Comment("what `shipland security init` was asked; `security renew` reads it");
  e << YAML::BeginMap << YAML::Key << "domain" << YAML::Value << p.domain;
  e << YAML::Key << "days" << YAML::Value << days;
  e << YAML::Key << "hosts" << YAML::Value << YAML::BeginMap;
  for (const auto& [h, ids] : p.hosts) {
    e << YAML::Key << h << YAML::Value << YAML::Flow << ids;
  }
  e << YAML::EndMap << YAML::EndMap;
  WriteText(path.string(), std::string(e.c_str()) + "\n");
}

Policy ReadPolicy(const fs::path& path) {
  Policy p;
  try {
    const YAML::Node n = YAML::LoadFile(path.string());
    p.domain = n["domain"].as<int>();
    for (const auto& h : n["hosts"]) {
      p.hosts.emplace_back(h.first.as<std::string>(), h.second.as<std::vector<std::string>>());
    }
  } catch (const YAML::Exception& e) {
    throw SecurityError(path.string() + ": not the policy `shipland security init` writes (" +
                        e.what() + ")");
  }
  if (p.hosts.empty()) throw SecurityError(path.string() + ": names no host");
  return p;
}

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

void CheckReadable(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw SecurityError(path + ": " + (errno == ENOENT ? "missing" : std::strerror(errno)));
  }
  if (::access(path.c_str(), R_OK) != 0) {
    throw SecurityError(path + ": not readable: " + std::strerror(errno));
  }
}

pki::Cert LoadCa(const std::string& path, const char* what) {
  CheckReadable(path);
  pki::Cert ca = [&] {
    try {
      return pki::ReadCert(path);
    } catch (const SecurityError& e) {
      throw SecurityError(std::string(e.what()) + " (the " + what + ")");
    }
  }();
  if (!pki::IsCa(ca.get()) || !pki::IssuedBy(ca.get(), ca.get())) {
    throw SecurityError(path + ": the " + what + " must be a self-signed CA certificate (" +
                        pki::SubjectOf(ca.get()) + " is not)");
  }
  const std::time_t now = std::time(nullptr);
  if (now > pki::NotAfter(ca.get())) {
    throw SecurityError(path + ": the " + what + " expired on " + Date(pki::NotAfter(ca.get())));
  }
  return ca;
}

}  // namespace

std::vector<std::string> IdentityNames() {
  std::vector<std::string> names = topo::RoleNames();
  for (const char* n : {topo::kRecorder, "monitor", "launch", "bench"}) names.emplace_back(n);
  return names;
}

Grant GrantOf(const std::string& identity) {
  Grant g;
  const auto add = [](std::vector<std::string>& v, const std::string& t) {
    if (std::find(v.begin(), v.end(), t) == v.end()) v.push_back(t);
  };
  if (identity == topo::kRecorder) {
    // Everything there is to read; its only output is its own ComponentStatus.
    for (const auto& t : topo::Topics()) add(g.subscribe, t.name);
    add(g.subscribe, topo::kComponentStatus);
    add(g.subscribe, topo::kFaultEvent);
    add(g.publish, topo::kComponentStatus);
  } else if (identity == "monitor") {
    add(g.subscribe, topo::kComponentStatus);
  } else if (identity == "launch") {
    add(g.subscribe, topo::kComponentStatus);
    add(g.subscribe, topo::kLandingStatus);
    add(g.publish, topo::kFaultEvent);
  } else if (identity == "bench") {
    add(g.publish, kBenchPing);
    add(g.publish, kBenchPong);
    add(g.subscribe, kBenchPing);
    add(g.subscribe, kBenchPong);
  } else {
    topo::Role(identity);  // throws for an unknown name
    for (const auto& t : topo::OutputsOf(identity)) add(g.publish, t.name);
    add(g.publish, topo::kComponentStatus);
    for (const auto mode : {topo::Mode::kLockstep, topo::Mode::kRealtime}) {
      for (const auto& in : topo::InputsOf(identity, mode)) add(g.subscribe, in.topic);
    }
  }
  return g;
}

Mode ModeFromString(const std::string& mode) {
  if (mode == "encrypt") return Mode::kEncrypt;
  if (mode == "sign") return Mode::kSign;
  throw SecurityError("security mode '" + mode + "': expected encrypt or sign");
}

const char* ToString(Mode mode) {
  return mode == Mode::kEncrypt ? "encrypt" : "sign";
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
  std::map<Mode, std::string> governance;
  for (const Mode m : {Mode::kEncrypt, Mode::kSign}) {
    governance[m] =
        pki::SignSmime(GovernanceXml(m, policy.domain), perm_ca.cert.get(), perm_ca.key.get());
  }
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
  for (const auto& [host, ids] : policy.hosts) {
    const fs::path h = dir / "hosts" / host;
    for (const auto& id : ids) {
      IssueIdentity(h, id, id_ca, perm_ca, days, policy.domain);
      ++issued;
    }
    spdlog::info("{}: {} identities reissued; copy it to {} again", h.string(), ids.size(), host);
  }
  spdlog::info("{} certificates and permissions reissued, valid until {}", issued,
               Date(now + static_cast<std::time_t>(days) * 86400));
}

std::vector<CertificateInfo> Check(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw SecurityError(dir + ": not a directory");
  std::vector<CertificateInfo> out;
  const std::time_t now = std::time(nullptr);
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) throw SecurityError(dir + ": " + ec.message());
    if (!it->is_regular_file() || it->path().extension() != ".pem") continue;
    if (it->path().filename() == "key.pem") continue;
    pki::Cert c = pki::ReadCert(it->path().string());
    CertificateInfo i;
    i.file = it->path().string();
    i.subject = pki::SubjectOf(c.get());
    i.issuer = pki::IssuerOf(c.get());
    i.not_after = Date(pki::NotAfter(c.get()));
    i.days_left = static_cast<double>(pki::NotAfter(c.get()) - now) / 86400.0;
    out.push_back(i);
  }
  std::sort(out.begin(), out.end(),
            [](const CertificateInfo& a, const CertificateInfo& b) { return a.file < b.file; });
  if (out.empty()) throw SecurityError(dir + ": holds no certificate (*.pem)");
  return out;
}

std::string HostDirectory(const std::string& dir, const std::string& host) {
  const fs::path d = fs::absolute(dir);
  if (fs::exists(d / kIdentityCa)) return d.lexically_normal().string();
  if (fs::exists(d / "hosts" / host / kIdentityCa)) return (d / "hosts" / host).string();
  std::vector<std::string> hosts;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(d / "hosts", ec)) {
    if (e.is_directory()) hosts.push_back(e.path().filename().string());
  }
  if (hosts.size() == 1 && fs::exists(d / "hosts" / hosts[0] / kIdentityCa)) {
    return (d / "hosts" / hosts[0]).string();
  }
  std::string list;
  for (const auto& h : hosts) list += (list.empty() ? "" : ", ") + h;
  throw SecurityError(d.string() + ": no " + kIdentityCa + " here and no hosts/" + host + "/" +
                      (list.empty() ? std::string(" (not made by `shipland security init`)")
                                    : " (its hosts: " + list + ")"));
}

Credentials Load(const std::string& host_dir_arg, const std::string& identity, Mode mode) {
  const fs::path dir = fs::absolute(host_dir_arg).lexically_normal();
  Credentials c;
  c.identity = identity;
  c.mode = mode;
  c.identity_ca = (dir / kIdentityCa).string();
  c.permissions_ca = (dir / kPermissionsCa).string();
  c.governance = (dir / GovernanceFile(mode)).string();
  c.certificate = (dir / identity / "cert.pem").string();
  c.private_key = (dir / identity / "key.pem").string();
  c.permissions = (dir / identity / "permissions.p7s").string();

  const pki::Cert id_ca = LoadCa(c.identity_ca, "identity CA");
  const pki::Cert perm_ca = LoadCa(c.permissions_ca, "permissions CA");
  if (X509_cmp(id_ca.get(), perm_ca.get()) == 0 ||
      X509_NAME_cmp(X509_get_subject_name(id_ca.get()), X509_get_subject_name(perm_ca.get())) ==
          0) {
    throw SecurityError(c.permissions_ca + ": the same CA as " + c.identity_ca +
                        ": with one CA, Fast DDS 2.9.1 lets a participant sign its own "
                        "permissions; use two (shipland security init does)");
  }

  CheckReadable(c.certificate);
  const pki::Cert cert = pki::ReadCert(c.certificate);
  if (!pki::IssuedBy(cert.get(), id_ca.get())) {
    throw SecurityError(c.certificate + ": not issued by the identity CA " +
                        pki::SubjectOf(id_ca.get()) + " of " + c.identity_ca +
                        " (its issuer: " + pki::IssuerOf(cert.get()) + ")");
  }
  const std::time_t now = std::time(nullptr);
  if (now < pki::NotBefore(cert.get())) {
    throw SecurityError(c.certificate + ": not valid before " + Date(pki::NotBefore(cert.get())) +
                        " (now " + Date(now) + ")");
  }
  if (now > pki::NotAfter(cert.get())) {
    throw SecurityError(c.certificate + ": expired on " + Date(pki::NotAfter(cert.get())) +
                        " (now " + Date(now) + "): renew it with `shipland security renew`");
  }

  CheckReadable(c.private_key);
  struct stat st {};
  ::stat(c.private_key.c_str(), &st);
  if ((st.st_mode & 0077) != 0) {
    char mode_text[8];
    std::snprintf(mode_text, sizeof mode_text, "%04o", st.st_mode & 07777);
    throw SecurityError(c.private_key + ": readable by other users (mode " + mode_text +
                        "): chmod 600 it");
  }
  const pki::Key key = pki::ReadKey(c.private_key);
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    pki::OpenSslErrors();
    throw SecurityError(c.private_key + ": not the key of " + c.certificate);
  }

  for (const std::string* doc : {&c.governance, &c.permissions}) {
    CheckReadable(*doc);
    std::string content;
    try {
      content = pki::VerifySmime(ReadText(*doc), perm_ca.get());
    } catch (const SecurityError& e) {
      throw SecurityError(*doc + ": refused: " + e.what() + " (the permissions CA of " +
                          c.permissions_ca + " must sign it)");
    }
    if (doc == &c.permissions &&
        content.find("<subject_name>" + XmlEscape(pki::SubjectOf(cert.get())) +
                     "</subject_name>") == std::string::npos) {
      throw SecurityError(*doc + ": grants nothing to " + pki::SubjectOf(cert.get()) +
                          ", the subject of " + c.certificate);
    }
  }
  c.peers = ReadPeers(dir);
  c.expires = pki::NotAfter(cert.get());
  c.expiring = c.certificate;
  for (const auto& [ca, file] :
       {std::pair{&id_ca, &c.identity_ca}, {&perm_ca, &c.permissions_ca}}) {
    if (pki::NotAfter(ca->get()) < c.expires) {
      c.expires = pki::NotAfter(ca->get());
      c.expiring = *file;
    }
  }
  c.expiring += " on " + Date(c.expires);
  return c;
}

std::vector<std::pair<std::string, std::string>> ParticipantProperties(const Credentials& c) {
  const auto uri = [](const std::string& p) { return "file://" + p; };
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {"dds.sec.auth.builtin.PKI-DH.identity_ca", uri(c.identity_ca)},
      {"dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(c.certificate)},
      {"dds.sec.auth.builtin.PKI-DH.private_key", uri(c.private_key)},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {"dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(c.permissions_ca)},
      {"dds.sec.access.builtin.Access-Permissions.governance", uri(c.governance)},
      {"dds.sec.access.builtin.Access-Permissions.permissions", uri(c.permissions)},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace shipland::security
