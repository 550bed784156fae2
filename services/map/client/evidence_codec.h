#ifndef ALTPILOT_SERVICES_MAP_CLIENT_EVIDENCE_CODEC_H_
#define ALTPILOT_SERVICES_MAP_CLIENT_EVIDENCE_CODEC_H_

#include "altpilot/v1/audit.pb.h"
#include "services/map/landmark_audit.h"

// Landmark audit evidence between its domain type and the wire (altpilot/v1/audit.proto), for
// the car that produces it and the map service that aggregates it.
namespace altpilot::map::client {

v1::EvidenceBatch EvidenceToProto(const EvidenceBatch& batch);
// Field for field; ValidateEvidenceBatch judges the result.
EvidenceBatch EvidenceFromProto(const v1::EvidenceBatch& batch);

}  // namespace altpilot::map::client

#endif  // ALTPILOT_SERVICES_MAP_CLIENT_EVIDENCE_CODEC_H_
