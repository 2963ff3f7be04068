#include "tadds/dds/security.hpp"

#include <fmt/format.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>
#include <tinyxml2.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <sstream>

#include "tadds/core/error.hpp"

namespace tadds::dds {
namespace fdds = eprosima::fastdds::dds;
namespace fs = std::filesystem;
namespace sp = security_property;

std::string SecurityIdentity::identity_ca() const {
  return (fs::path(dir) / "identity_ca.pem").string();
}
std::string SecurityIdentity::certificate() const {
  return (fs::path(dir) / name / "cert.pem").string();
}
std::string SecurityIdentity::private_key() const {
  return (fs::path(dir) / name / "key.pem").string();
}
std::string SecurityIdentity::permissions_ca() const {
  return (fs::path(dir) / "permissions_ca.pem").string();
}
std::string SecurityIdentity::governance() const {
  return (fs::path(dir) / "governance.p7s").string();
}
std::string SecurityIdentity::permissions() const {
  return (fs::path(dir) / name / "permissions.p7s").string();
}

namespace {

const std::string* find_property(const fdds::DomainParticipantQos& qos, const std::string& name) {
  for (const auto& p : qos.properties().properties())
    if (p.name() == name) return &p.value();
  return nullptr;
}

// ---- OpenSSL helpers (RAII) ----
struct BioFree {
  void operator()(BIO* b) const { BIO_free_all(b); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct KeyFree {
  void operator()(EVP_PKEY* k) const { EVP_PKEY_free(k); }
};
struct StoreFree {
  void operator()(X509_STORE* s) const { X509_STORE_free(s); }
};
struct StoreCtxFree {
  void operator()(X509_STORE_CTX* c) const { X509_STORE_CTX_free(c); }
};
struct Pkcs7Free {
  void operator()(PKCS7* p) const { PKCS7_free(p); }
};
struct StackFree {
  void operator()(STACK_OF(X509) * s) const { sk_X509_free(s); }
};
using Bio = std::unique_ptr<BIO, BioFree>;
using Cert = std::unique_ptr<X509, X509Free>;
using Key = std::unique_ptr<EVP_PKEY, KeyFree>;

std::string openssl_error() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out.empty() ? std::string("no detail from OpenSSL") : out;
}

/// One file named by a security property: its path (file: URI stripped) and what to call it.
struct NamedFile {
  std::string property;
  std::string path;
  std::string what;  ///< "identity certificate", ...
  std::string describe() const { return fmt::format("{} {} ({})", what, path, property); }
};

NamedFile named_file(const fdds::DomainParticipantQos& qos, const char* property, const char* what,
                     const std::string& profile) {
  const std::string* v = find_property(qos, property);
  if (v == nullptr || v->empty())
    throw Error(
        fmt::format("participant profile '{}' enables DDS-Security but names no {} (property {}): give --security DIR "
                    "--identity NAME (scripts/security-init.sh makes DIR) or name the file in the profile",
                    profile, what, property));
  std::string path = *v;
  // Fast DDS 2.9 takes file://PATH (file:///abs/path, file://relative/path) and nothing else here.
  if (path.rfind("file://", 0) != 0)
    throw Error(fmt::format("participant profile '{}': {} '{}' ({}): Fast DDS 2.9 reads only file://PATH URIs", profile,
                            what, *v, property));
  path = path.substr(7);
  return {property, path, what};
}

std::string read_file(const NamedFile& f) {
  std::error_code ec;
  if (!fs::exists(f.path, ec)) throw Error(fmt::format("{}: no such file", f.describe()));
  if (fs::is_directory(f.path, ec)) throw Error(fmt::format("{}: is a directory, not a file", f.describe()));
  std::ifstream in(f.path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot read it ({})", f.describe(), std::strerror(errno)));
  std::ostringstream s;
  s << in.rdbuf();
  if (s.str().empty()) throw Error(fmt::format("{}: the file is empty", f.describe()));
  return s.str();
}

Bio mem_bio(const std::string& text) {
  return Bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
}

std::string asn1_time_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (t == nullptr || ASN1_TIME_to_tm(t, &tm) != 1) return "?";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string subject_rfc2253(X509* cert) {
  Bio b(BIO_new(BIO_s_mem()));
  X509_NAME_print_ex(b.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  char* data = nullptr;
  const long n = BIO_get_mem_data(b.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

Cert load_certificate(const NamedFile& f) {
  const std::string text = read_file(f);
  Bio b = mem_bio(text);
  ERR_clear_error();
  Cert c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) throw Error(fmt::format("{}: not a PEM X.509 certificate ({})", f.describe(), openssl_error()));
  return c;
}

void require_valid_now(X509* cert, const NamedFile& f) {
  if (X509_cmp_current_time(X509_get0_notBefore(cert)) >= 0)
    throw Error(fmt::format("{}: not valid yet: valid from {} (is this host's clock right?)", f.describe(),
                            asn1_time_text(X509_get0_notBefore(cert))));
  if (X509_cmp_current_time(X509_get0_notAfter(cert)) <= 0)
    throw Error(fmt::format("{}: expired on {}", f.describe(), asn1_time_text(X509_get0_notAfter(cert))));
}

/// The content of an S/MIME document, verified to be signed by `ca`'s key (as Fast DDS verifies
/// governance and permissions: the signer is the permissions CA itself).
std::string verified_smime(const NamedFile& doc, X509* ca, const NamedFile& ca_file) {
  const std::string text = read_file(doc);
  Bio in = mem_bio(text);
  BIO* content = nullptr;
  ERR_clear_error();
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &content));
  Bio content_owner(content);
  if (!p7)
    throw Error(fmt::format("{}: not an S/MIME signed document ({}); sign it with openssl smime -sign -text",
                            doc.describe(), openssl_error()));
  std::unique_ptr<STACK_OF(X509), StackFree> signers(sk_X509_new_null());
  sk_X509_push(signers.get(), ca);
  Bio out(BIO_new(BIO_s_mem()));
  ERR_clear_error();
  if (PKCS7_verify(p7.get(), signers.get(), nullptr, content, out.get(),
                   PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN) != 1)
    throw Error(
        fmt::format("{}: its signature does not verify with the permissions CA {}: the document was changed after "
                    "signing or signed by another CA ({})",
                    doc.describe(), ca_file.path, openssl_error()));
  char* data = nullptr;
  const long n = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(n));
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

/// RFC 2253 components in order, spaces around ',' and '=' ignored (Fast DDS compares this way).
std::vector<std::string> name_components(const std::string& rfc2253) {
  std::vector<std::string> out;
  std::string cur;
  for (std::size_t i = 0; i <= rfc2253.size(); ++i) {
    if (i == rfc2253.size() || (rfc2253[i] == ',' && (i == 0 || rfc2253[i - 1] != '\\'))) {
      const auto eq = cur.find('=');
      out.push_back(eq == std::string::npos ? trim(cur) : trim(cur.substr(0, eq)) + "=" + trim(cur.substr(eq + 1)));
      cur.clear();
    } else {
      cur += rfc2253[i];
    }
  }
  return out;
}

/// "YYYY-MM-DDTHH:MM:SS" (UTC, as in DDS-Security permissions) as seconds since the epoch; -1 if bad.
long long xml_time(const char* text) {
  if (text == nullptr) return -1;
  std::tm tm{};
  std::istringstream s(trim(text));
  s >> std::get_time(&tm, "%Y-%m-%dT%H:%M:%S");
  if (s.fail()) return -1;
  return static_cast<long long>(timegm(&tm));
}

const char* child_text(const tinyxml2::XMLElement* e, const char* name) {
  const auto* c = e == nullptr ? nullptr : e->FirstChildElement(name);
  return c == nullptr ? nullptr : c->GetText();
}

void collect_topics(const tinyxml2::XMLElement* rule, const char* kind, std::vector<std::string>& out) {
  for (const auto* k = rule->FirstChildElement(kind); k != nullptr; k = k->NextSiblingElement(kind))
    for (const auto* ts = k->FirstChildElement("topics"); ts != nullptr; ts = ts->NextSiblingElement("topics"))
      for (const auto* t = ts->FirstChildElement("topic"); t != nullptr; t = t->NextSiblingElement("topic"))
        if (t->GetText() != nullptr) out.push_back(trim(t->GetText()));
}

}  // namespace

bool security_enabled(const fdds::DomainParticipantQos& qos) {
  const std::string* v = find_property(qos, sp::kAuthPlugin);
  return v != nullptr && !v->empty();
}

void add_security_files(fdds::DomainParticipantQos& qos, const SecurityIdentity& id, const std::string& profile) {
  if (!security_enabled(qos))
    throw Error(fmt::format(
        "participant profile '{}' does not enable DDS-Security (no {} property): the files of --security belong "
        "to a secure profile (tadds.participant.secure, ...)",
        profile, sp::kAuthPlugin));
  if (id.dir.empty() || id.name.empty()) throw Error("DDS-Security: the identity needs both a directory and a name");
  const auto uri = [](const std::string& p) {
    std::error_code ec;
    return "file://" + fs::absolute(p, ec).lexically_normal().string();
  };
  const std::pair<const char*, std::string> files[] = {
      {sp::kIdentityCa, id.identity_ca()}, {sp::kIdentityCertificate, id.certificate()},
      {sp::kPrivateKey, id.private_key()}, {sp::kPermissionsCa, id.permissions_ca()},
      {sp::kGovernance, id.governance()},  {sp::kPermissions, id.permissions()}};
  for (const auto& [name, path] : files) {
    if (const std::string* v = find_property(qos, name))
      throw Error(fmt::format(
          "participant profile '{}' already names {} = '{}': its own files are used as they are; do not combine "
          "it with --security (or remove the file properties from the profile)",
          profile, name, *v));
  }
  for (const auto& [name, path] : files) qos.properties().properties().emplace_back(name, uri(path));
}

SecurityFilesInfo check_security_files(const fdds::DomainParticipantQos& qos, const std::string& profile) {
  for (const char* plugin : {sp::kAccessPlugin, sp::kCryptoPlugin}) {
    const std::string* v = find_property(qos, plugin);
    if (v == nullptr || v->empty())
      throw Error(
          fmt::format("participant profile '{}' enables authentication but not {} (tadds needs access "
                      "control and cryptography with it: see tadds.participant.secure)",
                      profile, plugin));
  }
  const NamedFile ica = named_file(qos, sp::kIdentityCa, "identity CA certificate", profile);
  const NamedFile crt = named_file(qos, sp::kIdentityCertificate, "identity certificate", profile);
  const NamedFile key = named_file(qos, sp::kPrivateKey, "private key", profile);
  const NamedFile pca = named_file(qos, sp::kPermissionsCa, "permissions CA certificate", profile);
  const NamedFile gov = named_file(qos, sp::kGovernance, "governance document", profile);
  const NamedFile per = named_file(qos, sp::kPermissions, "permissions document", profile);

  SecurityFilesInfo info;
  info.certificate = crt.path;
  info.permissions = per.path;

  // Identity: CA, certificate (validity, signed by the CA), private key (belongs to it).
  const Cert ca = load_certificate(ica);
  require_valid_now(ca.get(), ica);
  const Cert cert = load_certificate(crt);
  require_valid_now(cert.get(), crt);
  {
    std::unique_ptr<X509_STORE, StoreFree> store(X509_STORE_new());
    X509_STORE_add_cert(store.get(), ca.get());
    std::unique_ptr<X509_STORE_CTX, StoreCtxFree> ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    if (X509_verify_cert(ctx.get()) != 1) {
      const int err = X509_STORE_CTX_get_error(ctx.get());
      throw Error(fmt::format("{}: not accepted by the identity CA {}: {}", crt.describe(), ica.path,
                              X509_verify_cert_error_string(err)));
    }
  }
  info.subject = subject_rfc2253(cert.get());
  info.not_after = asn1_time_text(X509_get0_notAfter(cert.get()));
  {
    const std::string text = read_file(key);
    Bio b = mem_bio(text);
    ERR_clear_error();
    Key k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
    if (!k)
      throw Error(fmt::format("{}: not a PEM private key, or one protected by a password ({})", key.describe(),
                              openssl_error()));
    if (X509_check_private_key(cert.get(), k.get()) != 1)
      throw Error(fmt::format("{}: does not belong to the identity certificate {} (subject {})", key.describe(),
                              crt.path, info.subject));
  }

  // Access control: the permissions CA, the signed governance and permissions.
  const Cert pca_cert = load_certificate(pca);
  require_valid_now(pca_cert.get(), pca);
  {
    const std::string xml = verified_smime(gov, pca_cert.get(), pca);
    tinyxml2::XMLDocument doc;
    if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
      throw Error(fmt::format("{}: the signed content is not valid XML (line {}: {})", gov.describe(),
                              doc.ErrorLineNum(), doc.ErrorStr()));
    const auto* root = doc.RootElement();
    if (root == nullptr || root->FirstChildElement("domain_access_rules") == nullptr)
      throw Error(fmt::format("{}: not a DDS-Security governance document (no <domain_access_rules>)", gov.describe()));
  }
  const std::string xml = verified_smime(per, pca_cert.get(), pca);
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw Error(fmt::format("{}: the signed content is not valid XML (line {}: {})", per.describe(), doc.ErrorLineNum(),
                            doc.ErrorStr()));
  const auto* perms = doc.RootElement() == nullptr ? nullptr : doc.RootElement()->FirstChildElement("permissions");
  if (perms == nullptr)
    throw Error(fmt::format("{}: not a DDS-Security permissions document (no <permissions>)", per.describe()));
  const auto want = name_components(info.subject);
  std::vector<std::string> others;
  for (const auto* g = perms->FirstChildElement("grant"); g != nullptr; g = g->NextSiblingElement("grant")) {
    const char* sn = child_text(g, "subject_name");
    if (sn == nullptr) continue;
    if (name_components(sn) != want) {
      others.push_back(trim(sn));
      continue;
    }
    const auto* validity = g->FirstChildElement("validity");
    const long long nb = xml_time(child_text(validity, "not_before"));
    const long long na = xml_time(child_text(validity, "not_after"));
    if (nb < 0 || na < 0)
      throw Error(
          fmt::format("{}: the grant of {} has no readable <validity> (not_before / not_after as "
                      "YYYY-MM-DDTHH:MM:SS)",
                      per.describe(), info.subject));
    const long long now = static_cast<long long>(std::time(nullptr));
    if (now < nb)
      throw Error(fmt::format("{}: the grant of {} is not valid yet: from {} UTC (is this host's clock right?)",
                              per.describe(), info.subject, trim(child_text(validity, "not_before"))));
    if (now > na)
      throw Error(fmt::format("{}: the grant of {} expired on {} UTC", per.describe(), info.subject,
                              trim(child_text(validity, "not_after"))));
    info.grant_until = trim(child_text(validity, "not_after")) + "Z";
    for (const auto* r = g->FirstChildElement("allow_rule"); r != nullptr; r = r->NextSiblingElement("allow_rule")) {
      collect_topics(r, "publish", info.publish);
      collect_topics(r, "subscribe", info.subscribe);
    }
    return info;
  }
  throw Error(fmt::format(
      "{}: no grant for {}, the subject of the identity certificate {} (grants for: {}); the subject_name must "
      "name the same components in the same order",
      per.describe(), info.subject, crt.path,
      others.empty() ? std::string("none") : fmt::format("{}", fmt::join(others, "; "))));
}

std::string subject_common_name(const std::string& subject) {
  const bool oneline = !subject.empty() && subject[0] == '/';
  const char sep = oneline ? '/' : ',';
  std::size_t pos = 0;
  while (pos <= subject.size()) {
    const std::size_t end = subject.find(sep, pos);
    const std::string part = trim(subject.substr(pos, end == std::string::npos ? std::string::npos : end - pos));
    if (part.rfind("CN=", 0) == 0) return trim(part.substr(3));
    if (part.rfind("CN =", 0) == 0) return trim(part.substr(4));
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return {};
}

}  // namespace tadds::dds
