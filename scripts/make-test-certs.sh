#!/usr/bin/env bash
# A test CA and two node certificates (edge, car) for mutual TLS between car and edge, for local
# runs and tests only:  scripts/make-test-certs.sh DIR
# Writes DIR/ca.pem, DIR/{edge,car}.pem and DIR/{edge,car}.key. Each node certificate is valid as
# server and as client (extendedKeyUsage serverAuth, clientAuth) for localhost, 127.0.0.1 and the
# addresses of the split test (10.200.0.1 edge, 10.200.0.2 car). Keys are unencrypted: never use
# these for a real vehicle.
set -euo pipefail
dir=${1:?usage: $0 DIR}
mkdir -p "$dir"
cd "$dir"
days=30
openssl req -x509 -newkey rsa:2048 -nodes -keyout ca.key -out ca.pem -days "$days" \
  -subj "/CN=altpilot test CA" -addext "basicConstraints=critical,CA:TRUE" \
  -addext "keyUsage=critical,keyCertSign,cRLSign" 2> /dev/null
for node in edge car; do
  openssl req -newkey rsa:2048 -nodes -keyout "$node.key" -out "$node.csr" -subj "/CN=$node" 2> /dev/null
  cat > "$node.ext" <<EXT
basicConstraints=CA:FALSE
keyUsage=critical,digitalSignature,keyEncipherment
extendedKeyUsage=serverAuth,clientAuth
subjectAltName=DNS:localhost,DNS:$node,IP:127.0.0.1,IP:10.200.0.1,IP:10.200.0.2
EXT
  openssl x509 -req -in "$node.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -out "$node.pem" -days "$days" \
    -extfile "$node.ext" 2> /dev/null
  rm -f "$node.csr" "$node.ext"
done
rm -f ca.srl
chmod 600 ./*.key
echo "wrote $dir/{ca.pem,edge.pem,edge.key,car.pem,car.key}"
