#include "pki.hpp"

#include <fcntl.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/rand.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace shipland::security::pki {
namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
using Pkcs7 = std::unique_ptr<PKCS7, Pkcs7Free>;
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};

[[noreturn]] void Fail(const std::string& what) {
  const std::string why = OpenSslErrors();
  throw SecurityError(why.empty() ? what : what + ": " + why);
}

std::string BioText(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return n > 0 ? std::string(data, static_cast<std::size_t>(n)) : std::string();
}

std::string NameText(const X509_NAME* name) {
  Bio b(BIO_new(BIO_s_mem()));
  // The flags Fast DDS's PKI-DH prints a certificate's subject with.
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return BioText(b.get());
}

std::time_t TimeOf(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return timegm(&tm);
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = X509V3_EXT_conf_nid(nullptr, &ctx, nid, value);
  if (ext == nullptr) Fail(std::string("cannot make the extension ") + OBJ_nid2sn(nid));
  const int ok = X509_add_ext(cert, ext, -1);
  X509_EXTENSION_free(ext);
  if (ok != 1) Fail(std::string("cannot add the extension ") + OBJ_nid2sn(nid));
}

}  // namespace

std::string OpenSslErrors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    const char* reason = ERR_reason_error_string(e);
    out += (out.empty() ? "" : "; ") + std::string(reason != nullptr ? reason : buf);
  }
  return out;
}

Key NewKey() {
  Key key(EVP_EC_gen("P-256"));
  if (!key) Fail("cannot generate a P-256 key");
  return key;
}

Cert Issue(const Subject& subject, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key,
           std::time_t not_before, int days, bool ca, bool signs_documents) {
  Cert cert(X509_new());
  if (!cert) Fail("cannot allocate a certificate");
  X509_set_version(cert.get(), 2);  // v3
  unsigned char serial[8];
  if (RAND_bytes(serial, sizeof serial) != 1) Fail("no random serial number");
  serial[0] &= 0x7f;  // positive
  BIGNUM* bn = BN_bin2bn(serial, sizeof serial, nullptr);
  BN_to_ASN1_INTEGER(bn, X509_get_serialNumber(cert.get()));
  BN_free(bn);
  X509_time_adj_ex(X509_getm_notBefore(cert.get()), 0, 0, &not_before);
  X509_time_adj_ex(X509_getm_notAfter(cert.get()), days, 0, &not_before);
  X509_NAME* name = X509_get_subject_name(cert.get());
  const auto add = [&](const char* field, const std::string& v) {
    if (X509_NAME_add_entry_by_txt(name, field, MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(v.c_str()), -1, -1,
                                   0) != 1) {
      Fail(std::string("cannot set the subject's ") + field);
    }
  };
  add("O", subject.organisation);
  add("CN", subject.common_name);
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : name);
  if (X509_set_pubkey(cert.get(), key) != 1) Fail("cannot set the certificate's key");
  X509* authority = issuer != nullptr ? issuer : cert.get();
  if (ca) {
    AddExtension(cert.get(), authority, NID_basic_constraints, "critical,CA:true");
    AddExtension(cert.get(), authority, NID_key_usage,
                 signs_documents ? "critical,digitalSignature,keyCertSign,cRLSign"
                                 : "critical,keyCertSign,cRLSign");
  } else {
    AddExtension(cert.get(), authority, NID_basic_constraints, "critical,CA:false");
    AddExtension(cert.get(), authority, NID_key_usage, "critical,digitalSignature,keyAgreement");
  }
  AddExtension(cert.get(), authority, NID_subject_key_identifier, "hash");
  AddExtension(cert.get(), authority, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) == 0) {
    Fail("cannot sign the certificate of " + subject.common_name);
  }
  return cert;
}

void WriteKey(const std::string& path, EVP_PKEY* key) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) throw SecurityError(path + ": cannot write: " + std::strerror(errno));
  ::fchmod(fd, 0600);  // also when the file was there with another mode
  FILE* f = ::fdopen(fd, "w");
  if (f == nullptr) {
    ::close(fd);
    throw SecurityError(path + ": cannot write: " + std::strerror(errno));
  }
  const int ok = PEM_write_PrivateKey(f, key, nullptr, nullptr, 0, nullptr, nullptr);
  if (std::fclose(f) != 0 || ok != 1) Fail(path + ": cannot write the key");
}

void WriteCert(const std::string& path, X509* cert) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw SecurityError(path + ": cannot write: " + std::strerror(errno));
  const int ok = PEM_write_X509(f, cert);
  if (std::fclose(f) != 0 || ok != 1) Fail(path + ": cannot write the certificate");
}

Key ReadKey(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) throw SecurityError(path + ": cannot read: " + std::strerror(errno));
  Key key(PEM_read_PrivateKey(f, nullptr, nullptr, nullptr));
  std::fclose(f);
  if (!key) Fail(path + ": not a PEM private key (without a passphrase)");
  return key;
}

Cert ReadCert(const std::string& path) {
  FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) throw SecurityError(path + ": cannot read: " + std::strerror(errno));
  Cert cert(PEM_read_X509(f, nullptr, nullptr, nullptr));
  std::fclose(f);
  if (!cert) Fail(path + ": not a PEM certificate");
  return cert;
}

std::string SignSmime(const std::string& content, X509* cert, EVP_PKEY* key) {
  Bio in(BIO_new_mem_buf(content.data(), static_cast<int>(content.size())));
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Pkcs7 p7(PKCS7_sign(cert, key, nullptr, in.get(), flags));
  if (!p7) Fail("cannot sign");
  Bio out(BIO_new(BIO_s_mem()));
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) Fail("cannot write S/MIME");
  return BioText(out.get());
}

std::string VerifySmime(const std::string& document, X509* ca) {
  Bio in(BIO_new_mem_buf(document.data(), static_cast<int>(document.size())));
  BIO* indata = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &indata));
  Bio content(indata);
  if (!p7) Fail("not an S/MIME signed document");
  std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    Fail("its signature does not verify with " + SubjectOf(ca));
  }
  // The signer must be the CA itself, not a certificate the CA issued.
  STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0);
  bool by_ca = signers != nullptr && sk_X509_num(signers) == 1 &&
               X509_cmp(sk_X509_value(signers, 0), ca) == 0;
  std::string signer = signers != nullptr && sk_X509_num(signers) > 0
                           ? SubjectOf(sk_X509_value(signers, 0))
                           : std::string("nobody");
  sk_X509_free(signers);
  if (!by_ca) throw SecurityError("signed by " + signer + ", not by " + SubjectOf(ca));
  return BioText(out.get());
}

std::string SubjectOf(X509* cert) {
  return NameText(X509_get_subject_name(cert));
}
std::string IssuerOf(X509* cert) {
  return NameText(X509_get_issuer_name(cert));
}
std::time_t NotBefore(X509* cert) {
  return TimeOf(X509_get0_notBefore(cert));
}
std::time_t NotAfter(X509* cert) {
  return TimeOf(X509_get0_notAfter(cert));
}
bool IsCa(X509* cert) {
  return X509_check_ca(cert) >= 1;
}

bool IssuedBy(X509* cert, X509* issuer) {
  if (X509_NAME_cmp(X509_get_issuer_name(cert), X509_get_subject_name(issuer)) != 0) return false;
  EVP_PKEY* key = X509_get0_pubkey(issuer);
  const bool ok = key != nullptr && X509_verify(cert, key) == 1;
  ERR_clear_error();
  return ok;
}

}  // namespace shipland::security::pki
