#pragma once
// The small PKI of a DELTA deployment's DDS Security, through OpenSSL's library (no openssl
// binary needed): an ECDSA P-256 CA, identities it signs, and S/MIME text signatures of the
// governance and permissions documents, the form Cyclone reads (`openssl smime -sign -text`).
#include <memory>
#include <string>

typedef struct evp_pkey_st EVP_PKEY;
typedef struct x509_st X509;

namespace delta::security {

struct PkeyFree {
  void operator()(EVP_PKEY* k) const;
};
struct X509Free {
  void operator()(X509* x) const;
};
using Key = std::unique_ptr<EVP_PKEY, PkeyFree>;
using Cert = std::unique_ptr<X509, X509Free>;

struct Credential {
  Key key;
  Cert cert;
};

// A self-signed CA certificate with subject O=`org`, CN=`common_name`, valid `days` from an hour ago.
Credential MakeCa(const std::string& org, const std::string& common_name, int days);
// An identity certificate signed by `ca`.
Credential MakeIdentity(const Credential& ca, const std::string& org, const std::string& common_name, int days,
                        long serial);

std::string KeyPem(const Key& k);
std::string CertPem(const Cert& c);
// `document` signed by `ca` as S/MIME text (multipart/signed, detached).
std::string SignSmime(const Credential& ca, const std::string& document);

// Checks (for tests and `delta security check`): `cert_pem` signed by `ca_pem`, and an S/MIME
// document signed by `ca_pem` whose content is returned. Throw std::runtime_error with the reason.
void VerifyCert(const std::string& ca_pem, const std::string& cert_pem);
std::string VerifySmime(const std::string& ca_pem, const std::string& smime);

}  // namespace delta::security
