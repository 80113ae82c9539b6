// The pieces of security.cpp's work that its files share: where the files are, how a text is
// read and written, the CA pair. Not part of the interface (security.hpp).
#pragma once

#include <ctime>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "pki.hpp"
#include "shipland/security/security.hpp"

namespace shipland::security::detail {
namespace fs = std::filesystem;

inline constexpr const char* kIdentityCa = "identity_ca.pem";
inline constexpr const char* kPermissionsCa = "permissions_ca.pem";
inline constexpr const char* kBenchPing = "shipland_bench/ping";
inline constexpr const char* kBenchPong = "shipland_bench/pong";

struct Authority {
  pki::Cert cert;
  pki::Key key;
};
struct Policy {
  int domain = -1;
  std::vector<std::pair<std::string, std::vector<std::string>>> hosts;
  std::vector<std::string> peers;
};

// documents.cpp: the documents
std::string GovernanceFile(Mode m);
std::string XmlTime(std::time_t t);
std::string XmlEscape(const std::string& s);
std::string DomainsXml(int domain, const std::string& indent);
std::string GovernanceXml(Mode mode, int domain);
std::string TopicsXml(const char* what, const std::vector<std::string>& topics);
std::string PermissionsXml(const std::string& identity, const std::string& subject,
                           std::time_t not_before, std::time_t not_after, int domain);

// store.cpp: the store
std::string ReadText(const std::string& path);
void WriteText(const std::string& path, const std::string& text);
std::string UtcTime(std::time_t t, const char* format);
std::string Date(std::time_t t);
void MakeDir(const fs::path& p, fs::perms mode);
void WritePeers(const fs::path& host_dir, const std::vector<std::string>& peers);
std::vector<std::string> ReadPeers(const fs::path& host_dir);
void WritePolicy(const fs::path& path, const Policy& p, int days);
Policy ReadPolicy(const fs::path& path);

// issuing.cpp: issuing
void IssueIdentity(const fs::path& host_dir, const std::string& name, const Authority& id_ca,
                   const Authority& perm_ca, int days, int domain);
void WriteCopyNote(const fs::path& host_dir, const std::string& host,
                   const std::vector<std::string>& ids);
Authority LoadAuthority(const fs::path& ca_dir, const std::string& stem);

// verification.cpp: verification
void CheckReadable(const std::string& path);
pki::Cert LoadCa(const std::string& path, const char* what);

}  // namespace shipland::security::detail
