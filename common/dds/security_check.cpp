#include "dds/security_check.hpp"

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <memory>
#include <string>

#include "dds/error.hpp"

namespace pf::dds {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;

[[noreturn]] void fail(const std::string& file, const std::string& reason) {
  throw DdsError("security: " + file + ": " + reason);
}

std::string openssl_reason() {
  const unsigned long e = ERR_get_error();
  ERR_clear_error();
  const char* r = e == 0 ? nullptr : ERR_reason_error_string(e);
  return r != nullptr ? r : "unreadable";
}

Cert load_cert(const std::string& path) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) fail(path, "cannot open");
  Cert c(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (!c) fail(path, "not a PEM certificate (" + openssl_reason() + ")");
  return c;
}

Store ca_store(const std::string& ca_path) {
  Store store(X509_STORE_new());
  Cert ca = load_cert(ca_path);
  if (!store || X509_STORE_add_cert(store.get(), ca.get()) != 1)
    fail(ca_path, "cannot use as CA: " + openssl_reason());
  return store;
}

// The signed document's content, after its signature was verified against the CA.
std::string verified_content(const std::string& path, X509_STORE* store) {
  Bio in(BIO_new_file(path.c_str(), "r"));
  if (!in) fail(path, "cannot open");
  BIO* content_raw = nullptr;
  Pkcs7 p7(SMIME_read_PKCS7(in.get(), &content_raw));
  Bio content(content_raw);
  if (!p7) fail(path, "not an S/MIME signed document (" + openssl_reason() + ")");
  Bio out(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store, content.get(), out.get(), PKCS7_TEXT) != 1) {
    fail(path, "bad signature: does not verify against the CA (" + openssl_reason() + ")");
  }
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string rfc2253_subject(X509* cert) {
  Bio out(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const auto a = text.find(open);
  if (a == std::string::npos) return {};
  const auto b = text.find(close, a + open.size());
  return b == std::string::npos ? std::string() : text.substr(a + open.size(), b - a - open.size());
}

std::string utc_now_iso() {
  const std::time_t now = std::time(nullptr);
  std::tm t{};
  gmtime_r(&now, &t);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &t);
  return buf;
}

}  // namespace

void check_security_files(const SecurityFiles& f) {
  Store store = ca_store(f.ca);
  Cert cert = load_cert(f.certificate);
  StoreCtx ctx(X509_STORE_CTX_new());
  if (!ctx || X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr) != 1)
    fail(f.certificate, "cannot check");
  if (X509_verify_cert(ctx.get()) != 1) {
    fail(f.certificate, std::string(X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get()))) +
                            " (checked against " + f.ca + ")");
  }
  verified_content(f.governance, store.get());
  const std::string permissions = verified_content(f.permissions, store.get());
  const std::string subject = rfc2253_subject(cert.get());
  if (permissions.find("<subject_name>" + subject + "</subject_name>") == std::string::npos) {
    fail(f.permissions, "subject '" + subject + "' of " + f.certificate + " is not in the permissions");
  }
  // ISO dates in one fixed format compare as text.
  const std::string now = utc_now_iso(), not_before = between(permissions, "<not_before>", "</not_before>"),
                    not_after = between(permissions, "<not_after>", "</not_after>");
  if (!not_after.empty() && now > not_after) fail(f.permissions, "expired on " + not_after + " (UTC)");
  if (!not_before.empty() && now < not_before)
    fail(f.permissions, "not valid before " + not_before + " (UTC)");
}

}  // namespace pf::dds
