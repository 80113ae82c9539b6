// The OpenSSL pieces shipland's security needs, with ownership: EC keys, X.509 certificates
// issued by a CA, S/MIME signing and verification. Errors throw SecurityError with OpenSSL's
// reason appended.
#pragma once

#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>

#include <ctime>
#include <memory>
#include <string>

#include "shipland/security/security.hpp"

namespace shipland::security::pki {

struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct CertFree {
  void operator()(X509* x) const { X509_free(x); }
};
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;
using Cert = std::unique_ptr<X509, CertFree>;

// OpenSSL's queued error reasons, as one string ("" when none).
std::string OpenSslErrors();

// A new ECDSA key on P-256 (what Fast DDS's PKI-DH signs with).
Key NewKey();

struct Subject {
  std::string common_name;  // CN
  std::string organisation = "shipland";
};

// A certificate for `key`, valid from `not_before` for `days`, issued by `issuer` (signed with
// `issuer_key`), or self-signed when issuer is null. `ca`: a CA certificate
// (basicConstraints=critical,CA:true, keyUsage=critical,keyCertSign,cRLSign, plus
// digitalSignature when `signs_documents`: OpenSSL's S/MIME verification, Fast DDS's too,
// refuses a signer whose key usage lacks it, "unsuitable certificate purpose"); else an end
// entity (CA:false, keyUsage=critical,digitalSignature,keyAgreement).
Cert Issue(const Subject& subject, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
           std::time_t not_before, int days, bool ca, bool signs_documents = false);

// PEM files. Writing a key makes the file mode 0600 before a byte is written.
void WriteKey(const std::string& path, EVP_PKEY* key);
void WriteCert(const std::string& path, X509* cert);
Key ReadKey(const std::string& path);
Cert ReadCert(const std::string& path);

// Clear-signed S/MIME (multipart/signed, text) of `content`, by `cert` with `key`.
std::string SignSmime(const std::string& content, X509* cert, EVP_PKEY* key);
// The content of an S/MIME document if a certificate issued by (or being) `ca` signed it;
// throws SecurityError with the reason otherwise.
std::string VerifySmime(const std::string& document, X509* ca);

// Subject and issuer as RFC 2253 strings (what Fast DDS compares the permissions' subject_name
// with), the validity as time_t.
std::string SubjectOf(X509* cert);
std::string IssuerOf(X509* cert);
std::time_t NotBefore(X509* cert);
std::time_t NotAfter(X509* cert);
bool IsCa(X509* cert);
// Whether `cert` carries a valid signature by `issuer`'s key and names it as issuer.
bool IssuedBy(X509* cert, X509* issuer);

}  // namespace shipland::security::pki
