// DDS Security for shipland: the credentials `shipland security init` makes (two CAs, one
// identity and one permissions document per process, a governance document per protection
// mode), their checks before a participant is created, and the Fast DDS properties that enforce
// them. The permissions follow the declared topology (sim/topology.hpp): a process may publish
// what the process table says it writes and subscribe what it reads, nothing else.
//
// Layout of DIR after `shipland security init DIR`:
//   DIR/ca/identity_ca.key, DIR/ca/permissions_ca.key   the CA keys: never copied to a host
//   DIR/ca/policy.yaml                                   what init was asked (renew reads it)
//   DIR/hosts/HOST/                                      what HOST receives, whole:
//     identity_ca.pem, permissions_ca.pem, governance_MODE.p7s for every mode (below)
//     NAME/cert.pem, NAME/key.pem, NAME/permissions.p7s  one per process placed on HOST
//   DIR/hosts/HOST/peers                                 every host's address, for discovery
//   DIR/hosts/HOST/COPY.txt                              which files go where
#pragma once

#include <ctime>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace shipland::security {

// A refused credential: what() is one line naming the file and the reason.
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The identities shipland issues: the four components, the recorder, the monitor, the launch
// (its supervisor reads ComponentStatus and LandingStatus and writes FaultEvent) and the bench.
std::vector<std::string> IdentityNames();
// The topics an identity may publish and subscribe, from the topology.
struct Grant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};
Grant GrantOf(const std::string& identity);

// How the governance protects what travels (docs/security.md, "Protection modes"; every mode
// authenticates each participant, controls who may join, read and write each topic, and
// protects discovery and liveliness):
//   kEncrypt         each sample's submessage encrypted and authenticated (the default)
//   kSign            each sample's submessage authenticated (GMAC), not encrypted
//   kMessageEncrypt  each RTPS message encrypted and authenticated once, whatever it carries
//   kMessageSign     each RTPS message authenticated once, not encrypted
//   kClearSteps      the per-step topics with access control only (their samples in clear and
//                    not authenticated on the wire), every other topic encrypted: for a link
//                    no one else can reach
enum class Mode { kEncrypt, kSign, kMessageEncrypt, kMessageSign, kClearSteps };
// Every mode, in the order above.
const std::vector<Mode>& Modes();
// "encrypt", "sign", "message-encrypt", "message-sign", "clear-steps"; throws SecurityError for
// anything else, listing them.
Mode ModeFromString(const std::string& mode);
const char* ToString(Mode mode);
// The names of Modes(), for a command line's check.
std::vector<std::string> ModeNames();

struct InitOptions {
  std::string dir;
  int days = 365;
  // Hosts and which identities each receives; empty: one host "local" with every identity.
  std::vector<std::pair<std::string, std::vector<std::string>>> hosts;
  // The DDS domain the permissions and governance apply to; -1: every domain (0-232).
  int domain = -1;
  // The hosts' IPv4 addresses, written to each host's `peers` (see Credentials::peers);
  // empty: 127.0.0.1.
  std::vector<std::string> peers;
};

// Creates the CAs and every host's files; refuses (SecurityError) when DIR/ca exists already.
// Logs each file it writes.
void Init(const InitOptions& options);

// Reissues every identity's key, certificate and permissions document, valid for `days` from
// now, from the CAs and the policy of an earlier Init; the CAs are not changed.
void Renew(const std::string& dir, int days);

struct CertificateInfo {
  std::string file;
  std::string subject;
  std::string issuer;
  std::string not_after;  // "2027-12-15 12:00:00 UTC"
  double days_left = 0;   // negative once expired
};
// Every certificate under DIR (the CAs and each host's), sorted by file name.
std::vector<CertificateInfo> Check(const std::string& dir);

// The checked credentials of one process.
struct Credentials {
  std::string identity;
  std::string identity_ca, certificate, private_key;
  std::string permissions_ca, governance, permissions;
  Mode mode = Mode::kEncrypt;
  // Where the other participants are: the addresses in the host directory's `peers` file (one
  // per line, # comments), 127.0.0.1 without one. Secured participants discover each other by
  // unicast to these (shipland/dds/participant.hpp says why).
  std::vector<std::string> peers;
  // The earliest end of validity among the certificate and the two CAs: after it, a handshake
  // with this identity fails (Fast DDS checks at the handshake only, so a session made before
  // goes on). expiring names the file and the date, e.g. ".../cert.pem on 2027-12-15 15:59:02 UTC".
  std::time_t expires = 0;
  std::string expiring;
};

// The directory a process of `host` uses under DIR: DIR itself when it holds identity_ca.pem,
// else DIR/hosts/HOST, else DIR/hosts/<the only host>.
std::string HostDirectory(const std::string& dir, const std::string& host);

// Checks one identity's files under a host directory before anything joins a domain: present
// and readable, the CAs self-signed CA certificates, the certificate issued by the identity CA
// and valid now (else the message gives its dates), the key the certificate's, the governance
// and the permissions signed by the permissions CA and by nothing else. Throws SecurityError.
Credentials Load(const std::string& host_dir, const std::string& identity, Mode mode);

// The participant properties that make Fast DDS enforce the credentials (absolute file:// URIs).
std::vector<std::pair<std::string, std::string>> ParticipantProperties(const Credentials& c);

}  // namespace shipland::security

namespace shipland::security {

// Checks `identity`'s credentials under DIR (a host directory, or an init directory with
// hosts/HOST/) and makes every participant this process creates afterwards use them. Throws
// SecurityError, naming the file and the reason, when any is refused. Returns the host
// directory used.
std::string Enable(const std::string& dir, const std::string& host, const std::string& identity,
                   Mode mode);

}  // namespace shipland::security
