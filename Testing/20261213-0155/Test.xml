<?xml version="1.0" encoding="UTF-8"?>
<Site BuildName="(empty)"
	BuildStamp="20261213-0155-Experimental"
	Name="(empty)"
	Generator="ctest-3.25.1"
	CompilerName=""
	CompilerVersion=""
	OSName="Linux"
	Hostname="vm"
	OSRelease="6.18.44-fc-v1607"
	OSVersion="#1 SMP PREEMPT_DYNAMIC @0"
	OSPlatform="x86_64"
	Is64Bits="1"
	VendorString="AuthenticAMD"
	VendorID="Advanced Micro Devices"
	FamilyID="26"
	ModelID="2"
	ProcessorCacheSize="1024"
	NumberOfLogicalCPU="2"
	NumberOfPhysicalCPU="2"
	TotalVirtualMemory="0"
	TotalPhysicalMemory="24105"
	LogicalProcessorsPerPhysical="1"
	ProcessorClockFrequency="2096"
	>
	<Testing>
		<StartDateTime>Dec 13 01:55 UTC</StartDateTime>
		<StartTestTime>1797126910</StartTestTime>
		<TestList/>
		<EndDateTime>Dec 13 01:55 UTC</EndDateTime>
		<EndTestTime>1797126910</EndTestTime>
		<ElapsedMinutes>0</ElapsedMinutes>
	</Testing>
</Site>
