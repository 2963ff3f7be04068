#pragma once
// DDS-Security files of a participant (docs/security.md): where they are, what they say, and a
// check of every one of them before a participant is created, so that a missing, unreadable,
// expired, wrongly signed or mismatched file fails with the file and the reason named instead of
// Fast DDS's generic "cannot create participant" (or a participant that silently matches nobody).
//
// A participant profile enables DDS-Security by naming the builtin plugins in its properties
// (qos/tadds_qos.xml: tadds.participant.secure*); the files come either from the profile itself or
// from a SecurityIdentity (`--security DIR --identity NAME`, the layout of scripts/security-init.sh):
//   DIR/identity_ca.pem  DIR/permissions_ca.pem  DIR/governance.p7s
//   DIR/NAME/cert.pem    DIR/NAME/key.pem        DIR/NAME/permissions.p7s

#include <cstdint>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <functional>
#include <string>
#include <vector>

namespace tadds::dds {

/// Fast DDS 2.9 property names of the builtin security plugins.
namespace security_property {
inline constexpr const char* kAuthPlugin = "dds.sec.auth.plugin";
inline constexpr const char* kAccessPlugin = "dds.sec.access.plugin";
inline constexpr const char* kCryptoPlugin = "dds.sec.crypto.plugin";
inline constexpr const char* kIdentityCa = "dds.sec.auth.builtin.PKI-DH.identity_ca";
inline constexpr const char* kIdentityCertificate = "dds.sec.auth.builtin.PKI-DH.identity_certificate";
inline constexpr const char* kPrivateKey = "dds.sec.auth.builtin.PKI-DH.private_key";
inline constexpr const char* kPermissionsCa = "dds.sec.access.builtin.Access-Permissions.permissions_ca";
inline constexpr const char* kGovernance = "dds.sec.access.builtin.Access-Permissions.governance";
inline constexpr const char* kPermissions = "dds.sec.access.builtin.Access-Permissions.permissions";
}  // namespace security_property

/// An identity of a directory made by scripts/security-init.sh.
struct SecurityIdentity {
  std::string dir;   ///< the directory (absolute or relative to the working directory)
  std::string name;  ///< the identity: mins, simu-<id>, align, monitor, latency, ...

  std::string identity_ca() const;
  std::string certificate() const;
  std::string private_key() const;
  std::string permissions_ca() const;
  std::string governance() const;
  std::string permissions() const;
};

/// True if the QoS enables DDS-Security (names an authentication plugin).
bool security_enabled(const eprosima::fastdds::dds::DomainParticipantQos& qos);

/// Adds the file properties of `id` (absolute file: URIs) to the QoS of participant profile
/// `profile`. Throws tadds::Error if the profile already names one of those files (a profile is
/// never overridden) or does not enable DDS-Security.
void add_security_files(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityIdentity& id,
                        const std::string& profile);

/// What the files of a secure participant say (for the log line of a role).
struct SecurityFilesInfo {
  std::string certificate;             ///< the identity certificate file
  std::string subject;                 ///< its subject, RFC 2253 (CN=...,O=...,C=...)
  std::string not_after;               ///< its end of validity (UTC, ISO 8601)
  std::string permissions;             ///< the permissions document
  std::string grant_until;             ///< the grant's not_after (UTC)
  std::vector<std::string> publish;    ///< topics (expressions) the grant allows to publish
  std::vector<std::string> subscribe;  ///< ... and to subscribe
};

/// Checks every file the security properties of `qos` name, as Fast DDS will use them: readable;
/// CA and identity certificates parse and are valid now; the identity certificate is signed by the
/// identity CA and the private key belongs to it; governance and permissions are S/MIME documents
/// signed by the permissions CA; the permissions grant the certificate's subject (same order of
/// components, as Fast DDS compares) and the grant is valid now. Throws tadds::Error naming the
/// file (and the property that named it) and the reason. `profile` is only used in messages.
SecurityFilesInfo check_security_files(const eprosima::fastdds::dds::DomainParticipantQos& qos,
                                       const std::string& profile);

/// What a secure participant saw of its remote peers' security (docs/security.md, "Health").
/// Fast DDS 2.9 makes these observable: a remote participant authorized or refused
/// (DomainParticipantListener::onParticipantAuthentication, reported by the side whose check
/// failed), remote permissions that do not verify and remote endpoints refused by access control
/// (Fast DDS's error log, which names the GUIDs), and a remote participant that announced itself
/// with an identity token but was not authenticated within the timeout (the side that did not do
/// the failing check sees only this).
struct SecurityEvent {
  enum class Kind {
    authenticated,          ///< a remote participant was authenticated and authorized
    authentication_failed,  ///< refused (or not authenticated within the timeout)
    access_denied,          ///< a remote writer or reader refused by access control
  };
  Kind kind = Kind::authenticated;
  std::string remote;   ///< GUID (prefix) of the remote participant or endpoint
  std::string subject;  ///< the certificate subject it announced ("" if none: an unsecured participant)
  std::string topic;    ///< access_denied: the topic
  std::string message;  ///< readable, names all of the above
};
const char* to_string(SecurityEvent::Kind kind);
using SecurityEventCallback = std::function<void(const SecurityEvent&)>;

/// Counts of SecurityEvents, per distinct remote participant or endpoint.
struct SecurityCounters {
  std::uint64_t authenticated = 0;
  std::uint64_t authentication_failures = 0;
  std::uint64_t access_denied = 0;
};

/// The common name (CN) of a certificate subject, RFC 2253 ("CN=simu-1,O=tadds,C=ZZ") or OpenSSL's
/// one-line form ("/C=ZZ/O=tadds/CN=simu-1", which Fast DDS's identity tokens carry); "" if none.
std::string subject_common_name(const std::string& subject);

}  // namespace tadds::dds
