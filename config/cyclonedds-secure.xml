<?xml version="1.0" encoding="UTF-8"?>
<!-- Cyclone DDS 0.10.2 on loopback with DDS Security (docs/security.md): the loopback settings
     of cyclonedds-loopback.xml plus authentication, access control and encryption. One file
     serves every participant; Cyclone expands the environment variables when it reads it:
       DFCOV_PKI_DIR   the folder scripts/make-test-pki.sh wrote (absolute path)
       DFCOV_IDENTITY  whose identity and permissions: agent-<id>, sim or launcher
       DFCOV_DDS_SECURITY_LIBDIR  where the plugins are; default Debian's non-standard folder
                       /usr/lib/x86_64-linux-gnu/libddsc0debian (other architectures:
                       /usr/lib/<triplet>/libddsc0debian)
     `dfsim run ... --mode processes --secure PKI_DIR` sets the first two for each child. -->
<CycloneDDS xmlns="https://cdds.io/config"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:schemaLocation="https://cdds.io/config https://raw.githubusercontent.com/eclipse-cyclonedds/cyclonedds/releases/0.10.x/etc/cyclonedds.xsd">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface address="127.0.0.1"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>120</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
    </Discovery>
    <Security>
      <Authentication>
        <Library path="${DFCOV_DDS_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_auth.so"
                 initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${DFCOV_PKI_DIR}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${DFCOV_PKI_DIR}/${DFCOV_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${DFCOV_PKI_DIR}/${DFCOV_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="${DFCOV_DDS_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_ac.so"
                 initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${DFCOV_PKI_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${DFCOV_PKI_DIR}/governance.p7s</Governance>
        <Permissions>file:${DFCOV_PKI_DIR}/${DFCOV_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="${DFCOV_DDS_SECURITY_LIBDIR:-/usr/lib/x86_64-linux-gnu/libddsc0debian}/libdds_security_crypto.so"
                 initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
