#include "pki.hpp"

#include <stdexcept>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

namespace delta::security {

void PkeyFree::operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
void X509Free::operator()(X509* x) const { X509_free(x); }

namespace {

struct BioFree {
  void operator()(BIO* b) const { BIO_free(b); }
};
using Bio = std::unique_ptr<BIO, BioFree>;

[[noreturn]] void Fail(const std::string& what) {
  char buf[256] = "";
  ERR_error_string_n(ERR_get_error(), buf, sizeof buf);
  throw std::runtime_error(what + ": " + buf);
}

template <class T>
T* Check(T* p, const char* what) {
  if (!p) Fail(what);
  return p;
}

void CheckOk(int rc, const char* what) {
  if (rc <= 0) Fail(what);
}

Bio MemBio(const std::string& s) {
  return Bio(Check(BIO_new_mem_buf(s.data(), static_cast<int>(s.size())), "BIO_new_mem_buf"));
}

std::string Drain(BIO* b) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(b, &data);
  return std::string(data, static_cast<size_t>(n));
}

void AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  X509_EXTENSION* ext = Check(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), "X509V3_EXT_conf_nid");
  CheckOk(X509_add_ext(cert, ext, -1), "X509_add_ext");
  X509_EXTENSION_free(ext);
}

Cert NewCert(EVP_PKEY* key, const std::string& org, const std::string& cn, int days, long serial) {
  Cert c(Check(X509_new(), "X509_new"));
  CheckOk(X509_set_version(c.get(), 2), "X509_set_version");
  CheckOk(ASN1_INTEGER_set(X509_get_serialNumber(c.get()), serial), "serial");
  // An hour back: a peer whose clock is a little behind still accepts the certificate.
  Check(X509_gmtime_adj(X509_getm_notBefore(c.get()), -3600), "notBefore");
  Check(X509_gmtime_adj(X509_getm_notAfter(c.get()), 86400L * days), "notAfter");
  CheckOk(X509_set_pubkey(c.get(), key), "X509_set_pubkey");
  X509_NAME* name = X509_get_subject_name(c.get());
  CheckOk(X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(org.c_str()), -1,
                                     -1, 0),
          "subject O");
  CheckOk(X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, reinterpret_cast<const unsigned char*>(cn.c_str()), -1,
                                     -1, 0),
          "subject CN");
  return c;
}

Key NewKey() { return Key(Check(EVP_EC_gen("P-256"), "EVP_EC_gen(P-256)")); }

}  // namespace

Credential MakeCa(const std::string& org, const std::string& common_name, int days) {
  Key key = NewKey();
  Cert cert = NewCert(key.get(), org, common_name, days, 1);
  CheckOk(X509_set_issuer_name(cert.get(), X509_get_subject_name(cert.get())), "issuer");
  AddExtension(cert.get(), cert.get(), NID_basic_constraints, "critical,CA:TRUE");
  AddExtension(cert.get(), cert.get(), NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  CheckOk(X509_sign(cert.get(), key.get(), EVP_sha256()), "signing the CA");
  return {std::move(key), std::move(cert)};
}

Credential MakeIdentity(const Credential& ca, const std::string& org, const std::string& common_name, int days,
                        long serial) {
  Key key = NewKey();
  Cert cert = NewCert(key.get(), org, common_name, days, serial);
  CheckOk(X509_set_issuer_name(cert.get(), X509_get_subject_name(ca.cert.get())), "issuer");
  AddExtension(cert.get(), ca.cert.get(), NID_basic_constraints, "critical,CA:FALSE");
  AddExtension(cert.get(), ca.cert.get(), NID_key_usage, "critical,digitalSignature,keyAgreement");
  CheckOk(X509_sign(cert.get(), ca.key.get(), EVP_sha256()), "signing an identity");
  return {std::move(key), std::move(cert)};
}

std::string KeyPem(const Key& k) {
  Bio b(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  CheckOk(PEM_write_bio_PrivateKey(b.get(), k.get(), nullptr, nullptr, 0, nullptr, nullptr), "writing a key");
  return Drain(b.get());
}

std::string CertPem(const Cert& c) {
  Bio b(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  CheckOk(PEM_write_bio_X509(b.get(), c.get()), "writing a certificate");
  return Drain(b.get());
}

std::string SignSmime(const Credential& ca, const std::string& document) {
  constexpr int kFlags = PKCS7_DETACHED | PKCS7_TEXT;
  Bio in = MemBio(document);
  PKCS7* p7 = Check(PKCS7_sign(ca.cert.get(), ca.key.get(), nullptr, in.get(), kFlags), "PKCS7_sign");
  Bio data = MemBio(document);
  Bio out(Check(BIO_new(BIO_s_mem()), "BIO_new"));
  const int rc = SMIME_write_PKCS7(out.get(), p7, data.get(), kFlags);
  PKCS7_free(p7);
  CheckOk(rc, "SMIME_write_PKCS7");
  return Drain(out.get());
}

namespace {

Cert ReadCert(const std::string& pem) {
  Bio b = MemBio(pem);
  return Cert(Check(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr), "reading a certificate"));
}

}  // namespace

void VerifyCert(const std::string& ca_pem, const std::string& cert_pem) {
  Cert ca = ReadCert(ca_pem), cert = ReadCert(cert_pem);
  X509_STORE* store = Check(X509_STORE_new(), "X509_STORE_new");
  X509_STORE_add_cert(store, ca.get());
  X509_STORE_CTX* ctx = X509_STORE_CTX_new();
  X509_STORE_CTX_init(ctx, store, cert.get(), nullptr);
  const int ok = X509_verify_cert(ctx);
  const int err = X509_STORE_CTX_get_error(ctx);
  X509_STORE_CTX_free(ctx);
  X509_STORE_free(store);
  if (ok != 1) throw std::runtime_error(std::string("certificate not valid: ") + X509_verify_cert_error_string(err));
}

std::string VerifySmime(const std::string& ca_pem, const std::string& smime) {
  Cert ca = ReadCert(ca_pem);
  Bio in = MemBio(smime);
  BIO* content = nullptr;
  PKCS7* p7 = Check(SMIME_read_PKCS7(in.get(), &content), "reading S/MIME");
  X509_STORE* store = X509_STORE_new();
  X509_STORE_add_cert(store, ca.get());
  Bio out(BIO_new(BIO_s_mem()));
  const int ok = PKCS7_verify(p7, nullptr, store, content, out.get(), PKCS7_TEXT);
  PKCS7_free(p7);
  X509_STORE_free(store);
  BIO_free(content);
  if (ok != 1) Fail("S/MIME signature not valid");
  return Drain(out.get());
}

}  // namespace delta::security
