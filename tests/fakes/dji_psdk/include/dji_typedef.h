/* SPDX-License-Identifier: Apache-2.0 */
/* Test fake of the parts of DJI Payload SDK 3.x's dji_typedef.h that FlyCo's flight-controller
 * adapter uses, declared from the SDK's documented API (../shared/reference/hal-protocols.md
 * section 3). Not DJI's header: the real one replaces this when building with the SDK. */
#ifndef FLYCO_FAKE_DJI_TYPEDEF_H
#define FLYCO_FAKE_DJI_TYPEDEF_H
#include <stdint.h>

typedef uint64_t T_DjiReturnCode;
#define DJI_ERROR_SYSTEM_MODULE_CODE_SUCCESS 0x000
/* Any non-zero value is a failure; the fake uses these two. */
#define FLYCO_FAKE_PSDK_ERROR_NO_AUTHORITY 0x0E5
#define FLYCO_FAKE_PSDK_ERROR_REFUSED 0x0E6

typedef struct {
  float x;
  float y;
  float z;
} T_DjiVector3f;

typedef struct {
  uint32_t millisecond;
  uint32_t microsecond;
} T_DjiDataTimestamp;

#endif
