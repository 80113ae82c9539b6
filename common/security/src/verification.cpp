// Verification: the checks before a participant joins (files present and readable, signed by
// their CA, in date), `security check`, and Fast DDS's security properties.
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

}  // namespace detail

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

namespace {
// A host directory with the default mode's governance but not this mode's was made before
// the mode existed: refused with the remedy.
void CheckModeKnown(const fs::path& dir, const std::string& governance, Mode mode) {
  if (fs::exists(governance) || !fs::exists(dir / GovernanceFile(Mode::kEncrypt))) return;
  throw SecurityError(governance + ": missing: the directory was made before the " +
                      std::string(ToString(mode)) +
                      " mode existed; `shipland security renew` on its init directory writes "
                      "every mode's governance (then copy the host's directory again)");
}
// The identity's certificate: issued by the identity CA, and valid now.
pki::Cert CheckCertificate(const Credentials& c, const pki::Cert& id_ca) {
  CheckReadable(c.certificate);
  pki::Cert cert = pki::ReadCert(c.certificate);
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
  return cert;
}

// The identity's private key: the certificate's, and readable by its owner alone.
void CheckPrivateKey(const Credentials& c, const pki::Cert& cert) {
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
}

}  // namespace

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

  const pki::Cert cert = CheckCertificate(c, id_ca);
  CheckPrivateKey(c, cert);

  CheckModeKnown(dir, c.governance, mode);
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
