/* SPDX-License-Identifier: Apache-2.0 */
/* Test fake of the DJI PSDK telemetry-subscription API that FlyCo's adapter calls. Topic names
 * and data layouts as documented for PSDK 3.x; the numeric topic values here are the fake's own
 * (the adapter uses the names only). */
#ifndef FLYCO_FAKE_DJI_FC_SUBSCRIPTION_H
#define FLYCO_FAKE_DJI_FC_SUBSCRIPTION_H
#include "dji_typedef.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
  DJI_FC_SUBSCRIPTION_TOPIC_QUATERNION = 1,
  DJI_FC_SUBSCRIPTION_TOPIC_VELOCITY = 2,
  DJI_FC_SUBSCRIPTION_TOPIC_POSITION_FUSED = 3,
  DJI_FC_SUBSCRIPTION_TOPIC_ALTITUDE_FUSED = 4,
  DJI_FC_SUBSCRIPTION_TOPIC_BATTERY_INFO = 5,
  DJI_FC_SUBSCRIPTION_TOPIC_STATUS_FLIGHT = 6,
} E_DjiFcSubscriptionTopic;

typedef enum {
  DJI_DATA_SUBSCRIPTION_TOPIC_1_HZ = 1,
  DJI_DATA_SUBSCRIPTION_TOPIC_5_HZ = 5,
  DJI_DATA_SUBSCRIPTION_TOPIC_10_HZ = 10,
  DJI_DATA_SUBSCRIPTION_TOPIC_50_HZ = 50,
  DJI_DATA_SUBSCRIPTION_TOPIC_100_HZ = 100,
  DJI_DATA_SUBSCRIPTION_TOPIC_200_HZ = 200,
  DJI_DATA_SUBSCRIPTION_TOPIC_400_HZ = 400,
} E_DjiDataSubscriptionTopicFreq;

typedef T_DjiReturnCode (*DjiReceiveDataOfTopicCallback)(const uint8_t* data, uint16_t dataSize,
                                                         const T_DjiDataTimestamp* timestamp);

typedef struct {
  float q0; /* w */
  float q1;
  float q2;
  float q3;
} T_DjiFcSubscriptionQuaternion; /* body FRD -> ground NED */

typedef struct {
  T_DjiVector3f data; /* north, east, up (the SDK flips z to up-positive) */
  uint8_t health : 1;
  uint8_t reserve : 7;
} T_DjiFcSubscriptionVelocity;

typedef struct {
  double longitude; /* rad */
  double latitude;  /* rad */
  float altitude;   /* m, WGS84 */
  uint16_t visibleSatelliteNumber;
} T_DjiFcSubscriptionPositionFused;

typedef float T_DjiFcSubscriptionAltitudeFused;

typedef struct {
  uint32_t capacity;  /* mAh */
  int32_t voltage;    /* mV */
  int32_t current;    /* mA */
  uint8_t percentage; /* % */
} T_DjiFcSubscriptionBatteryInfo;

typedef uint8_t T_DjiFcSubscriptionFlightStatus; /* 0 stopped, 1 on ground, 2 in air */

T_DjiReturnCode DjiFcSubscription_Init(void);
T_DjiReturnCode DjiFcSubscription_DeInit(void);
T_DjiReturnCode DjiFcSubscription_SubscribeTopic(E_DjiFcSubscriptionTopic topic,
                                                 E_DjiDataSubscriptionTopicFreq frequency,
                                                 DjiReceiveDataOfTopicCallback callback);
T_DjiReturnCode DjiFcSubscription_GetLatestValueOfTopic(E_DjiFcSubscriptionTopic topic, uint8_t* data,
                                                        uint32_t dataSizeOfTopic, T_DjiDataTimestamp* timestamp);

#ifdef __cplusplus
}
#endif
#endif
